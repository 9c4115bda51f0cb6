/* main.c — the tmusim binary: everything lives in cli_main(). */
#include <stdio.h>
#include <unistd.h>

#include "cli_main.h"

int main(int argc, char **argv)
{
	/* Not a terminal: one buffer for the whole of a command's text, so a
	 * failed write (a full disk) fails in the final flush, whose errno
	 * cli_main reports, not in an earlier flush whose errno is gone. */
	static char buf[1 << 18];
	if (!isatty(STDOUT_FILENO))
		setvbuf(stdout, buf, _IOFBF, sizeof(buf));
	return cli_main(argc, argv, stdout, stderr);
}
