/* fuzz_common.h - what the libFuzzer harnesses share: a silent diagnostics sink and one scratch file. */
#ifndef AEROLIN_FUZZ_COMMON_H
#define AEROLIN_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* /dev/null, opened once: diagnostics are exercised (formatted, located) but never printed, so a run
 * of millions of inputs does not flood the log. With AEROLIN_FUZZ_DIAG set: stderr (triage). */
FILE *fuzz_devnull(void);

/* The absolute path of this process's scratch file (made on first use with mkstemp under $TMPDIR or
 * /tmp, removed at exit), for the importers that only read from a path. */
const char *fuzz_scratch_path(void);

/* Replaces the scratch file's content with data[0..size). Returns 0, or -1 if it cannot be written
 * (the harness then skips the input: a full disk is not a finding). */
int fuzz_scratch_write(const uint8_t *data, size_t size);

#endif /* AEROLIN_FUZZ_COMMON_H */
