/* cmd_config.c — `spurdyn config --dump`: the complete configuration
 * (defaults, or the effective one with -c/--set) with comments. */
#include <stdio.h>

#include "cli.h"

static const char *help =
    "usage: spurdyn config --dump [-c FILE] [--set section.key=value ...]\n"
    "Prints every configuration key with its value, unit, allowed range and\n"
    "meaning, as a valid INI file.\n";

int cmd_config(int argc, char **argv)
{
    cli_options o;
    int rc = cli_start(argc, argv, "config", "dump", help, &o);
    if (rc != CLI_GO_ON) return rc;
    if (!o.dump) CLI_USAGE("config: nothing to do (allowed: spurdyn config --dump [-c FILE] [--set ...])");
    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    /* --check: valid, nothing printed (cli.h) */
    rc = !o.check && sd_config_write(c, stdout, 1) ? EXIT_FAILURE_IO : EXIT_OK;
    sd_config_free(c);
    return rc;
}
