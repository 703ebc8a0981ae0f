/* fuzz_csv.c - libFuzzer harness: the input is a CSV file read by a model's table ... = csv("FILE"). */
#include "fuzz_common.h"

#include <stdlib.h>
#include <string.h>

#include "driver.h"
#include "core/core.h"

/* The table gets as many breakpoints as the input has fields (as the CSV reader splits them: commas,
 * blanks, line breaks, '#' comments), so a well-formed input is accepted and goes on through symbols
 * and differentiation of the lookup; a malformed one exercises the reader's located errors. */
#define FUZZ_CSV_MAX_POINTS 4096

static int count_fields(const uint8_t *s, size_t n)
{
    int fields = 0, in_field = 0;
    for (size_t i = 0; i < n && fields < FUZZ_CSV_MAX_POINTS; i++) {
        if (s[i] == '#') {
            while (i < n && s[i] != '\n')
                i++;
            in_field = 0;
        } else if (strchr(", \t\r\n", s[i]) && s[i]) {
            in_field = 0;
        } else if (!in_field) {
            in_field = 1;
            fields++;
        }
    }
    return fields < 2 ? 2 : fields;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fuzz_scratch_write(data, size) < 0)
        return 0;
    int n = count_fields(data, size);
    /* "k, " per breakpoint plus the fixed text and the path: all bounded. */
    size_t cap = (size_t)n * 8 + strlen(fuzz_scratch_path()) + 256, len = 0;
    char *text = malloc(cap);
    if (!text)
        return 0;
    len += (size_t)snprintf(text + len, cap - len, "model fz \"fuzz\"\nstates x\ninputs de\nbreakpoints A = [");
    for (int k = 0; k < n; k++)
        len += (size_t)snprintf(text + len, cap - len, "%s%d", k ? ", " : "", k);
    len += (size_t)snprintf(text + len, cap - len,
                            "]\ntable T(A linear) = csv(\"%s\")\n"
                            "der(x) = -x + T(x*x + de)\noutput y = T(3*x)\n", fuzz_scratch_path());

    aero_diag d;
    aero_model *m = NULL;
    aero_derived *dv = NULL;
    aero_diag_init(&d, fuzz_devnull());
    if (aero_derive("fuzz_csv.aero", text, len, &d, &m, &dv) == 0) {
        aero_derived_free(dv);
        aero_model_free(m);
    }
    free(text);
    return 0;
}
