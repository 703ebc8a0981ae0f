/* readfile.h - the one way the front end reads an input file: a regular file of bounded size, whole. */
#ifndef AEROLIN_GEN_FRONT_READFILE_H
#define AEROLIN_GEN_FRONT_READFILE_H

#include <stddef.h>

/* Every file the front end reads (the model, its CSV tables, DAVE-ML files) is at most this many
 * bytes, so a device, a runaway file or a typo cannot read until memory runs out
 * (docs/model-format.md, "Limits"). */
#define FE_MAX_INPUT_BYTES ((size_t)256 << 20)
#define FE_MAX_INPUT_TEXT "256 MiB"

typedef enum fe_read_status {
    FE_READ_OK = 0,
    FE_READ_OPEN,        /* open failed: errno says why */
    FE_READ_IO,          /* a read failed: errno says why */
    FE_READ_DIRECTORY,
    FE_READ_NOT_REGULAR, /* a device, FIFO or socket */
    FE_READ_TOO_LARGE    /* more than FE_MAX_INPUT_BYTES */
} fe_read_status;

/* Reads the regular file at path whole: *data (malloc'd, NUL-terminated after *len bytes) and *len.
 * The type and size are checked on the opened descriptor (fstat), so the file checked is the file
 * read; a FIFO is opened without blocking. On failure *data is NULL, and errno is kept for
 * FE_READ_OPEN and FE_READ_IO. */
fe_read_status fe_read_input(const char *path, char **data, size_t *len);

/* What is wrong, as the end of a sentence about the file ("is a directory"); for FE_READ_OPEN and
 * FE_READ_IO the caller words errno itself. */
const char *fe_read_problem(fe_read_status status);

/* A UTF-8 byte-order mark at the start of text: its length (3), else 0. Models and CSV files
 * skip it (columns count from after it). */
size_t fe_bom_length(const char *text, size_t len);

#endif /* AEROLIN_GEN_FRONT_READFILE_H */
