/* px-dump - print a pixcon stream as text, or its scene as .list (px-dump(1)). */
#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "dump.h"
#include "listwrite.h"
#include "stream.h"

static const char usage[] = "px-dump [-d | -s | -l] [-f FIRST-LAST] [FILE]";

struct cmdline {
	px_dump_opts opts;
	int list;          /* -l: canonical .list text */
	const char *input; /* NULL or "-": stdin */
};

static void parse_cmdline(int argc, char **argv, struct cmdline *c)
{
	memset(c, 0, sizeof *c);
	c->opts.first = 1;
	c->opts.last = INT_MAX;
	int i;
	for (i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (px_cli_common(a, usage))
			continue;
		if (!strcmp(a, "--")) {
			i++;
			break;
		}
		if (a[0] != '-' || !a[1])
			break;
		if (!strcmp(a, "-d"))
			c->opts.details = 1;
		else if (!strcmp(a, "-s"))
			c->opts.summary = 1;
		else if (!strcmp(a, "-l"))
			c->list = 1;
		else if (!strcmp(a, "-f"))
			px_cli_frames(argc, argv, &i, &c->opts.first, &c->opts.last);
		else
			px_die(PX_EXIT_INPUT, "unknown option '%s'\nusage: %s", a, usage);
	}
	if (i < argc)
		c->input = argv[i++];
	if (i < argc)
		px_die(PX_EXIT_INPUT, "only one input file, not '%s'\nusage: %s", argv[i], usage);
	if (c->opts.details + c->opts.summary + c->list > 1)
		px_die(PX_EXIT_INPUT, "-d, -s and -l exclude each other\nusage: %s", usage);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	px_error err = { 0 };
	px_cli_init(argc, argv, "px-dump");
	parse_cmdline(argc, argv, &c);
	px_reader *r = px_reader_open(c.input, &err);
	if (!r)
		px_die_err(&err);
	int ok = c.list ? px_list_write_stream(r, stdout, c.opts.first, c.opts.last, &err)
	                : px_dump_stream(r, stdout, &c.opts, &err);
	px_reader_close(r);
	if (!ok)
		px_die_err(&err);
	px_finish_stdout();
	return PX_EXIT_OK;
}
