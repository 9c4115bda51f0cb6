/* main.c — the tmusim binary: everything lives in cli_main(). */
#include <stdio.h>

#include "cli_main.h"

int main(int argc, char **argv)
{
	return cli_main(argc, argv, stdout, stderr);
}
