/* readfile.c - reads an input file whole, refusing what is not a regular file or is too large. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "front/alloc.h"
#include "front/readfile.h"

fe_read_status fe_read_input(const char *path, char **data, size_t *len)
{
    *data = NULL;
    *len = 0;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer; the descriptor is checked before any
     * byte is read, so a special file is never read at all. */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return FE_READ_OPEN;
    struct stat st;
    fe_read_status status = FE_READ_OK;
    if (fstat(fd, &st) != 0)
        status = FE_READ_IO;
    else if (S_ISDIR(st.st_mode))
        status = FE_READ_DIRECTORY;
    else if (!S_ISREG(st.st_mode))
        status = FE_READ_NOT_REGULAR;
    else if (st.st_size < 0 || (unsigned long long)st.st_size > FE_MAX_INPUT_BYTES)
        status = FE_READ_TOO_LARGE;
    if (status != FE_READ_OK) {
        int saved = errno;
        close(fd);
        errno = saved;
        return status;
    }
    /* The file may grow while it is read: read at most one byte more than the limit. */
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = fe_alloc(cap + 1);
    for (;;) {
        if (n == cap) {
            if (cap > FE_MAX_INPUT_BYTES) {
                status = FE_READ_TOO_LARGE;
                break;
            }
            cap = cap * 2 > FE_MAX_INPUT_BYTES + 1 ? FE_MAX_INPUT_BYTES + 1 : cap * 2;
            buf = fe_grow(buf, cap + 1);
        }
        ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            status = FE_READ_IO;
            break;
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    if (status == FE_READ_OK && n > FE_MAX_INPUT_BYTES)
        status = FE_READ_TOO_LARGE;
    int saved = errno;
    close(fd);
    if (status != FE_READ_OK) {
        free(buf);
        errno = saved;
        return status;
    }
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return FE_READ_OK;
}

const char *fe_read_problem(fe_read_status status)
{
    switch (status) {
    case FE_READ_DIRECTORY:
        return "is a directory";
    case FE_READ_NOT_REGULAR:
        return "is not a regular file";
    case FE_READ_TOO_LARGE:
        return "is larger than " FE_MAX_INPUT_TEXT;
    case FE_READ_OPEN:
        return "cannot be opened";
    case FE_READ_IO:
        return "cannot be read";
    case FE_READ_OK:
        break;
    }
    return "is fine";
}

size_t fe_bom_length(const char *text, size_t len)
{
    return len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
}
