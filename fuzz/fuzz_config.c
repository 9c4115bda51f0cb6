/* fuzz_config.c — libFuzzer target: the INI parser and, for inputs of one
 * line, the --set assignment parser; then the whole-configuration check. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "sim_config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char err[1400];
	struct sim_config cfg;
	sim_config_default(&cfg);
	if (sim_config_parse_ini(&cfg, (const char *)data, size, "fuzz.ini", err, sizeof(err)) == 0)
		sim_config_check(&cfg, err, sizeof(err));
	if (size < 512 && !memchr(data, '\n', size) && !memchr(data, '\0', size)) {
		char line[512];
		memcpy(line, data, size);
		line[size] = '\0';
		sim_config_default(&cfg);
		if (sim_config_set_assignment(&cfg, line, "--set", err, sizeof(err)) == 0)
			sim_config_check(&cfg, err, sizeof(err));
	}
	return 0;
}
