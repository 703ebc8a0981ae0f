/* bodies.c - the body of each generated function: its lowered assignment list as C statements. */
#include <stdio.h>
#include "back/back_internal.h"

static const char *const in_params[4] = {"x", "xd", "u", "p"};
static const int in_kind[4] = {AN_X, AN_XD, AN_U, AN_P};

/* Records which lookup variants function body L calls. */
void be_note_lookups(emitter *E, const aero_lowered *L)
{
    if (E->m->ntable <= 0) return; /* no lookups: not worth a pass over every node per function */
    for (int v = 0; v < E->g->n; v++) {
        const aero_node *nd = &E->g->nodes[v];
        if (nd->kind != AN_LOOKUP || L->temp_of[v] < 0 || nd->leaf < 0 || nd->leaf >= E->m->ntable)
            continue;
        if (L->lookup_grad[v])
            E->tab_grad[nd->leaf] = 1;
        else
            E->tab_value[nd->leaf] = 1;
    }
}

/* The breakpoint check: every argument of every lookup (those the evaluators
 * compute, in eval's order) that can lie on a jump (the plan's hits). Without
 * checks, the body of NAME_table_arg_values: the same arguments copied out. */
int be_breakpoint_body(emitter *E, aero_buf *body, int *nchecks, int checks_wanted)
{
    const aero_model *m = E->m;
    const aero_plan_fn *fn = &E->plan->hits;
    int nout = fn->nout;
    *nchecks = 0;
    if (!nout) return 0;
    aero_buf checks = {0};
    for (int o = 0; checks_wanted && o < nout; o++)
        aero_buf_printf(&checks, "    n = %s_on_breakpoint(%d, %d, a[%d], hits, max, n);\n",
                        m->name, E->tab_index[E->plan->check[o].table], E->plan->check[o].arg, o);
    if (!checks_wanted)
        aero_buf_printf(&checks, "    for (int i = 0; i < %d; i++)\n        args[i] = a[i];\n",
                        nout);
    const aero_lowered *L = E->hits;
    be_note_lookups(E, L);
    aero_buf_printf(body, checks_wanted ? "    double a[%d];\n    int n = 0;\n"
                                        : "    double a[%d];\n", nout);
    for (int i = 0; i < 4; i++)
        if (!L->uses_leaf[in_kind[i]]) aero_buf_printf(body, "    (void)%s;\n", in_params[i]);
    char err[256];
    int rc = aero_print_body(body, E->g, L, fn->outs, E->labels, err, sizeof err);
    if (rc < 0) aero_error(E->d, E->loc, "cannot print %s_breakpoint_hits: %s", m->name, err);
    if (checks.s) aero_buf_puts(body, checks.s);
    if (checks.failed) body->failed = 1;
    aero_buf_free(&checks);
    *nchecks = nout;
    return rc < 0 ? -2 : 0;
}

/* Prints one evaluator's body. */
int be_function_body(emitter *E, const aero_plan_fn *fn, const aero_lowered *L, aero_buf *body)
{
    for (int i = 0; i < 4; i++)
        if (!L->uses_leaf[in_kind[i]]) aero_buf_printf(body, "    (void)%s;\n", in_params[i]);
    for (int i = 0; i < fn->nblocks; i++) {
        int b = fn->blocks[i];
        int written = E->plan->pattern[b] ? E->plan->npattern[b] : E->plan->blk_len[b];
        if (!written) aero_buf_printf(body, "    (void)%s;\n", be_block_array[b]);
    }
    char err[256];
    int rc = aero_print_body(body, E->g, L, fn->outs, E->labels, err, sizeof err);
    if (rc < 0) aero_error(E->d, E->loc, "cannot print %s_%s: %s", E->m->name, fn->name, err);
    be_note_lookups(E, L);
    return rc < 0 ? -2 : 0;
}
