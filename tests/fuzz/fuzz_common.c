/* fuzz_common.c - the harnesses' shared sink and scratch file (see fuzz_common.h). */
#define _POSIX_C_SOURCE 200809L
#include "fuzz_common.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static FILE *devnull;
static char scratch[4096];

FILE *fuzz_devnull(void)
{
    if (getenv("AEROLIN_FUZZ_DIAG")) /* triage: see what the generator said about an input */
        return stderr;
    if (!devnull)
        devnull = fopen("/dev/null", "w");
    if (!devnull)
        abort(); /* no /dev/null: nothing sensible to fuzz against */
    return devnull;
}

static void remove_scratch(void)
{
    if (scratch[0])
        unlink(scratch);
    if (devnull)
        fclose(devnull);
    devnull = NULL;
}

const char *fuzz_scratch_path(void)
{
    if (scratch[0])
        return scratch;
    const char *dir = getenv("TMPDIR");
    if (!dir || !*dir || dir[0] != '/' || strchr(dir, '"'))
        dir = "/tmp"; /* absolute, and no '"': the path is written inside a model's string */
    snprintf(scratch, sizeof scratch, "%s/aerolin-fuzz-XXXXXX", dir);
    int fd = mkstemp(scratch);
    if (fd < 0)
        abort();
    close(fd);
    atexit(remove_scratch);
    return scratch;
}

int fuzz_scratch_write(const uint8_t *data, size_t size)
{
    FILE *f = fopen(fuzz_scratch_path(), "wb");
    if (!f)
        return -1;
    size_t put = size ? fwrite(data, 1, size, f) : 0;
    int bad = fclose(f) != 0 || put != size;
    return bad ? -1 : 0;
}
