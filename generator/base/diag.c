/* diag.c - compiler-style diagnostics ("file:line:col: error: message"), counted, never fatal. */
#include <stdarg.h>
#include "base/model.h"

void aero_diag_init(aero_diag *d, FILE *out)
{
    d->out = out ? out : stderr;
    d->errors = 0;
    d->warnings = 0;
}

static void report(aero_diag *d, aero_loc loc, const char *kind,
                   const char *fmt, va_list ap)
{
    FILE *out = d && d->out ? d->out : stderr;

    /* Print as much of the location as is known; a message always names
     * where it comes from so it can be found in a build log. */
    if (!loc.file)
        fputs("aerolin: ", out);
    else if (loc.line > 0 && loc.col > 0)
        fprintf(out, "%s:%d:%d: ", loc.file, loc.line, loc.col);
    else if (loc.line > 0)
        fprintf(out, "%s:%d: ", loc.file, loc.line);
    else
        fprintf(out, "%s: ", loc.file);
    fprintf(out, "%s: ", kind);
    vfprintf(out, fmt, ap);
    fputc('\n', out);
}

void aero_error(aero_diag *d, aero_loc loc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(d, loc, "error", fmt, ap);
    va_end(ap);
    if (d)
        d->errors++;
}

void aero_warning(aero_diag *d, aero_loc loc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(d, loc, "warning", fmt, ap);
    va_end(ap);
    if (d)
        d->warnings++;
}

void aero_note(aero_diag *d, aero_loc loc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(d, loc, "note", fmt, ap);
    va_end(ap);
}
