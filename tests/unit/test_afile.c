/* tests: libpx afile (temporary name, then rename) */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afile.h"
#include "unit.h"

static int count_entries(const char *dir)
{
	DIR *d = opendir(dir);
	int n = 0;
	struct dirent *e;
	while (d && (e = readdir(d)))
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
			n++;
	if (d)
		closedir(d);
	return n;
}

TEST(afile_commit_and_abort)
{
	char dir[] = "/tmp/px-afile-XXXXXX";
	CHECK(mkdtemp(dir) != NULL);
	char path[64], got[16] = { 0 };
	snprintf(path, sizeof path, "%s/out.txt", dir);
	px_afile af;
	px_error err;
	CHECK(px_afile_open(&af, path, &err));
	fputs("hello", af.f);
	/* while writing, only a hidden temporary exists */
	CHECK(access(path, F_OK) != 0);
	CHECK_EQ_INT(count_entries(dir), 1);
	CHECK(px_afile_commit(&af, &err));
	FILE *f = fopen(path, "r");
	CHECK(f && fread(got, 1, sizeof got - 1, f) == 5);
	if (f)
		fclose(f);
	CHECK_STR(got, "hello");
	CHECK(px_afile_open(&af, path, &err));
	fputs("partial", af.f);
	px_afile_abort(&af);
	CHECK_EQ_INT(count_entries(dir), 1); /* the committed file only */
	unlink(path);
	rmdir(dir);
}

TEST(afile_reports_an_impossible_directory)
{
	px_afile af;
	px_error err;
	CHECK(!px_afile_open(&af, "/dev/null/sub/out.png", &err));
	CHECK_EQ_INT(err.status, PX_EXIT_IO);
	CHECK(strstr(err.msg, "/dev/null/sub/out.png: cannot create a temporary file: ") != NULL);
}
