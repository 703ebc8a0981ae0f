/* fuzz_model.c - libFuzzer harness: model text in memory -> parse -> symbols -> differentiate (aero_derive). */
#include "fuzz_common.h"

#include "driver.h"
#include "core/core.h"

/* The model's name puts it in a directory that does not exist, so a relative csv("...") or daveml
 * path in the input names no real file: those readers have harnesses of their own. */
#define FUZZ_MODEL_FILE "/nonexistent-aerolin-fuzz/fuzz.aero"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    aero_diag d;
    aero_model *m = NULL;
    aero_derived *dv = NULL;
    aero_diag_init(&d, fuzz_devnull());
    /* The exact buffer, not NUL-terminated: the front end takes (text, len), so reading past len is a
     * finding ASan reports. */
    const char *text = size ? (const char *)data : ""; /* never NULL: NULL means "read the file" */
    if (aero_derive(FUZZ_MODEL_FILE, text, size, &d, &m, &dv) == 0) {
        aero_derived_free(dv);
        aero_model_free(m);
    }
    return 0;
}
