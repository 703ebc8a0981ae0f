/* load.c - a model file made into a loaded model: generated into a temporary directory, compiled, dlopen'ed. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "driver.h"

const char *cli_template_dir(void)
{
    const char *env = getenv("AEROLIN_TEMPLATES");
    return env && *env ? env : AEROLIN_TEMPLATE_DIR;
}

/* aero_generate_ex with the error count printed; the model comes back on success. */
int cli_generate(const char *path, const aero_gen_options *opt, aero_model **model_out)
{
    aero_diag d;
    aero_diag_init(&d, stderr);
    int rc = aero_generate_ex(path, opt, &d, model_out);
    if (d.errors)
        fprintf(stderr, "%d error%s generated.\n", d.errors, d.errors == 1 ? "" : "s");
    return rc == 0 ? 0 : CLI_EXIT_FAIL;
}

int cli_load_model(const char *path, cli_model *lm)
{
    lm->model = NULL;
    if (aero_cmodule_open(&lm->cm, "model", "aerolin", stderr) != 0)
        return CLI_EXIT_FAIL;
    aero_gen_options opt = {0};
    opt.outdir = lm->cm.dir;
    opt.template_dir = cli_template_dir();
    aero_model *m = NULL;
    if (cli_generate(path, &opt, &m) != 0)
        return CLI_EXIT_FAIL;
    int rc = aero_cmodule_load(&lm->cm, m->name, NULL, "aerolin", stderr);
    aero_model_free(m);
    if (rc != 0)
        return CLI_EXIT_FAIL;
    lm->model = (const aerolin_model *)lm->cm.descriptor;
    return 0;
}

void cli_unload_model(cli_model *lm)
{
    aero_cmodule_close(&lm->cm);
    lm->model = NULL;
}
