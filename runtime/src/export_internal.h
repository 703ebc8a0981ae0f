/* export_internal.h - the document writers of export_text.c and export_mat.c, called by export.c (not installed). */
#ifndef AEROLIN_EXPORT_INTERNAL_H
#define AEROLIN_EXPORT_INTERNAL_H

#include "rt_internal.h"

/* How the export files layer (on top of the runtime, after report.c), bottom first:
 * export_text.c (the label helpers below and the text writers), export_mat.c (uses those
 * helpers), export.c (validates a document, owns the atomic file handling and calls one
 * writer). The writers get only validated documents and call nothing of export.c. */

/* "name [unit]", or "name" for an empty or missing unit; names[i] NULL is "". */
RT_HIDDEN void rt_export_label(const char *const *names, const char *const *units, int i,
                               char *buf, size_t size);
/* names[i], "" for a missing array or entry. */
RT_HIDDEN const char *rt_export_entry(const char *const *names, int i);
/* 1 if the document holds tables named A, B, C and D (the .m builds ss() of them). */
RT_HIDDEN int rt_export_has_abcd(const aerolin_document *doc);

/* The text writers: everything to out; the caller checks ferror(out). */
RT_HIDDEN void rt_export_text(const aerolin_document *doc, FILE *out);
RT_HIDDEN void rt_export_csv(const aerolin_document *doc, FILE *out);
RT_HIDDEN void rt_export_json(const aerolin_document *doc, FILE *out);
RT_HIDDEN void rt_export_m(const aerolin_document *doc, FILE *out);

/* The MAT-file (v5) at path, created by the caller and empty. AEROLIN_OK, or a status with a
 * message in err. */
RT_HIDDEN int rt_export_mat(const aerolin_document *doc, const char *path, char *err,
                            size_t errlen);

#endif /* AEROLIN_EXPORT_INTERNAL_H */
