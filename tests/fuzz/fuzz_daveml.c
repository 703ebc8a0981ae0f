/* fuzz_daveml.c - libFuzzer harness: a DAVE-ML file -> read_info, translate, and the text through aero_derive. */
#include "fuzz_common.h"

#include <stdlib.h>
#include <string.h>

#include "driver.h"
#include "core/core.h"
#include "front/daveml.h"

/* Bounds on what one input may add to the wrapper model, so its cost follows the input's size. */
#define FUZZ_DML_MAX_BIND 256
#define FUZZ_DML_MAX_OUT 256

/* Every input variable of the file is bound to the state x, so the translated definitions depend on
 * it and differentiation has work to do; every computed one becomes an output (its Jacobians). */
static void derive_translated(const aero_daveml_info *info, const char *text)
{
    size_t cap = strlen(text) + 64, len = 0;
    for (int k = 0; k < info->nvar && k < FUZZ_DML_MAX_OUT; k++)
        cap += strlen(info->vars[k].ident) + 16;
    char *model = malloc(cap);
    if (!model)
        return;
    len += (size_t)snprintf(model, cap, "model fz \"fuzz\"\nstates x\n%sder(x) = -x\n", text);
    for (int k = 0, nout = 0; k < info->nvar && nout < FUZZ_DML_MAX_OUT; k++)
        if (info->vars[k].role == AERO_DML_COMPUTED) {
            len += (size_t)snprintf(model + len, cap - len, "output %s\n", info->vars[k].ident);
            nout++;
        }
    aero_diag d;
    aero_model *m = NULL;
    aero_derived *dv = NULL;
    aero_diag_init(&d, fuzz_devnull());
    if (aero_derive("fuzz_dml.aero", model, len, &d, &m, &dv) == 0) {
        aero_derived_free(dv);
        aero_model_free(m);
    }
    free(model);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fuzz_scratch_write(data, size) < 0)
        return 0;
    const char *path = fuzz_scratch_path();
    aero_diag d;
    aero_diag_init(&d, fuzz_devnull());

    /* What `aerolin verify` reads first: declarations and check cases. */
    aero_daveml_info info;
    memset(&info, 0, sizeof info);
    if (aero_daveml_read_info(path, &d, &info) != 0) {
        aero_daveml_info_free(&info);
        return 0; /* translate would refuse the same file */
    }
    const char *names[FUZZ_DML_MAX_BIND], *exprs[FUZZ_DML_MAX_BIND];
    int nbind = 0;
    for (int k = 0; k < info.nvar && nbind < FUZZ_DML_MAX_BIND; k++)
        if (info.vars[k].role == AERO_DML_INPUT) {
            names[nbind] = info.vars[k].varid;
            exprs[nbind++] = "x";
        }

    /* What a model's `daveml D = "file" { input = x, ... }` does. */
    aero_daveml_info tinfo;
    memset(&tinfo, 0, sizeof tinfo);
    char *text = NULL;
    int *lines = NULL, nlines = 0;
    aero_loc at = {"fuzz_dml.aero", 3, 1};
    if (aero_daveml_translate(path, "D", nbind, names, exprs, &at, &d, &text, &lines, &nlines,
                              &tinfo) == 0) {
        derive_translated(&tinfo, text);
        free(text);
        free(lines);
    }
    aero_daveml_info_free(&tinfo);
    aero_daveml_info_free(&info);
    return 0;
}
