/* daveml.c - DAVE-ML (AIAA S-119) import, the entry points: reads a .dml file with libxml2, writes model text. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>

#include "front/daveml_internal.h"
#include "front/readfile.h"

/* The translation works in three steps: collect every definition of the file (variables, breakpoint
 * sets, tables, functions) with its checks, then write the model text (breakpoints, tables, one `let`
 * per variable), then read the check cases. Every string made along the way goes into a pool that is
 * freed at the end, so the error paths need no bookkeeping. */

/* ---- collecting the variables ------------------------------------------------------------------- */
static void collect_variable(translator *t, xmlNode *n)
{
    const char *varid = attr(t, n, "varID");
    if (!varid || !*varid) {
        dml_err(t, n, "<variableDef> without a varID");
        return;
    }
    if (find_var(t, varid) >= 0) {
        dml_err(t, n, "a second variableDef with varID '%s' (the first is at line %d)", varid,
                t->vars[find_var(t, varid)].line);
        return;
    }
    int k = t->nvar++;
    t->vars = xgrow(t->vars, (size_t)t->nvar * sizeof *t->vars);
    t->vx = xgrow(t->vx, (size_t)t->nvar * sizeof *t->vx);
    aero_daveml_var *v = &t->vars[k];
    dml_varx *x = &t->vx[k];
    memset(v, 0, sizeof *v);
    memset(x, 0, sizeof *x);
    x->node = n;
    x->fn = -1;
    v->varid = (char *)varid;
    v->line = node_line(n);
    const char *name = attr(t, n, "name");
    v->name = trim_inplace(kstrdup(t, name ? name : ""));
    for (char *p = v->name; *p; p++)
        if ((unsigned char)*p < 0x20)
            *p = ' ';
    v->units = (char *)unit_text(t, attr(t, n, "units"));
    v->ident = (char *)make_ident(t, varid, NULL);
    claim_name(t, v->ident, kprintf(t, "variableDef '%s'", varid), n);
    int r = attr_number(t, n, "initialValue", &v->initial);
    v->has_initial = r > 0;
    r = attr_number(t, n, "minValue", &x->min);
    x->has_min = r > 0;
    r = attr_number(t, n, "maxValue", &x->max);
    x->has_max = r > 0;
    if (x->has_min && x->has_max && x->min > x->max)
        dml_err(t, n, "minValue %g is larger than maxValue %g", x->min, x->max);

    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c) || is_el(c, "isStdAIAA")) {
            continue;
        } else if (is_el(c, "isInput") || is_el(c, "isControl") || is_el(c, "isDisturbance") ||
                   is_el(c, "isState")) {
            /* a control or disturbance signal, or a state, is an input of the function block */
            v->is_input = 1;
        } else if (is_el(c, "isOutput") || is_el(c, "isStateDeriv")) {
            v->is_output = 1;
        } else if (is_el(c, "uncertainty")) {
            dml_warn(t, c, "<uncertainty> of '%s' is ignored: aerolin evaluates the nominal model", varid);
        } else if (is_el(c, "calculation")) {
            xmlNode *m = first_el(c->children);
            if (!is_el(m, "math") || next_el(m)) {
                dml_err(t, c, "<calculation> must hold exactly one <math> element");
                continue;
            }
            xmlNode *e = first_el(m->children);
            if (!e || next_el(e)) {
                dml_err(t, m, "<math> must hold exactly one expression");
                continue;
            }
            x->math = e;
        } else {
            dml_err(t, c, "<%s> inside <variableDef> is not supported", el_name(c));
        }
    }
}

/* ---- writing the model text -------------------------------------------------------------------------- */
static void emit_variable(translator *t, int k, const aero_loc *bind_loc)
{
    aero_daveml_var *v = &t->vars[k];
    dml_varx *x = &t->vx[k];
    t->cur_ident = v->ident;
    t->cur_line = v->line;
    t->naux = 0;
    const char *text = NULL;
    int line = v->line;
    if (x->math) {
        ex e = translate(t, x->math);
        text = e.s;
    } else if (x->fn >= 0) {
        dml_fn *f = &t->fns[x->fn];
        if (f->table < 0)
            return; /* reported */
        dml_table *tb = &t->tables[f->table];
        dml_variant *var = &tb->variants[f->variant];
        sbuf b = {0};
        sb_printf(&b, "%s(", var->ident);
        for (int a = 0; a < f->nargs; a++)
            sb_printf(&b, "%s%s", a ? ", " : "",
                      lookup_arg(t, &f->args[a], &t->bps[tb->bps[a]], var->modes[a]));
        sb_puts(&b, ")");
        text = keep(t, b.s);
        line = node_line(f->node);
    } else if (x->binding) {
        text = kprintf(t, "(%s)", x->binding);
        line = 0;
    } else if (v->has_initial) {
        text = number_ex(t, v->initial).s;
    } else {
        if (bind_loc) {
            aero_error(t->d, *bind_loc,
                       "DAVE-ML input '%s' of %s has no initialValue and is not bound here", v->varid,
                       t->path);
            aero_loc l = {t->path, v->line, 0};
            aero_note(t->d, l, "'%s' is declared here", v->varid);
            t->errors++;
        } else {
            dml_err(t, x->node, "input variable '%s' has no initialValue and is not bound", v->varid);
        }
        return;
    }
    if (!text)
        return;
    if (x->has_min || x->has_max) {
        char slo[40], shi[40];
        aero_number_text(x->min, slo);
        aero_number_text(x->max, shi);
        if (x->has_min && x->has_max)
            text = kprintf(t, "min(max(%s, %s), %s)", text, slo, shi);
        else if (x->has_min)
            text = kprintf(t, "max(%s, %s)", text, slo);
        else
            text = kprintf(t, "min(%s, %s)", text, shi);
    }
    emit_line(t, line, kprintf(t, "let %s = %s%s%s%s", v->ident, text, v->units[0] ? " [" : "",
                               v->units, v->units[0] ? "]" : ""));
}

/* The variables an expression refers to, by <ci>. */
static void collect_refs(translator *t, xmlNode *n, int **refs, int *nrefs)
{
    for (xmlNode *c = first_el(n); c; c = next_el(c)) {
        if (is_el(c, "ci")) {
            int v = find_var(t, text_of(t, c));
            if (v >= 0) {
                *refs = xgrow(*refs, (size_t)(*nrefs + 1) * sizeof **refs);
                (*refs)[(*nrefs)++] = v;
            }
        } else {
            collect_refs(t, c->children, refs, nrefs);
        }
    }
}

/* Emits variable k after the variables it uses (state: 0 new, 1 in progress, 2 written). A cycle is
 * left for the front end to report, with the names of the variables on it. */
static void emit_in_order(translator *t, int k, int *state, const aero_loc *bind_loc)
{
    if (state[k])
        return;
    state[k] = 1;
    int *refs = NULL, nrefs = 0;
    if (t->vx[k].math) {
        collect_refs(t, t->vx[k].math, &refs, &nrefs);
    } else if (t->vx[k].fn >= 0) {
        const dml_fn *f = &t->fns[t->vx[k].fn];
        for (int a = 0; a < f->nargs; a++) {
            refs = xgrow(refs, (size_t)(nrefs + 1) * sizeof *refs);
            refs[nrefs++] = f->args[a].var;
        }
    }
    for (int r = 0; r < nrefs; r++)
        emit_in_order(t, refs[r], state, bind_loc);
    free(refs);
    emit_variable(t, k, bind_loc);
    state[k] = 2;
}

/* ---- check cases ------------------------------------------------------------------------------------- */
/* The variable a check-case signal means: by varID, or by name (several variables may share a name:
 * an input signal then means the input, an output signal the output). */
static int resolve_signal(translator *t, xmlNode *sig, const char *name, const char *varid, int want_input)
{
    if (varid) {
        int k = find_var(t, varid);
        if (k < 0)
            dml_err(t, sig, "check case signal: no variableDef has varID '%s'", varid);
        return k;
    }
    int found = -1, nfound = 0, preferred = -1, npreferred = 0;
    for (int k = 0; k < t->nvar; k++) {
        if (strcmp(t->vars[k].name, name))
            continue;
        found = k;
        nfound++;
        int fits = want_input ? t->vars[k].role == AERO_DML_INPUT : t->vars[k].is_output;
        if (fits) {
            preferred = k;
            npreferred++;
        }
    }
    if (npreferred == 1)
        return preferred;
    if (nfound == 1)
        return found;
    if (nfound > 1) {
        dml_err(t, sig, "check case signal '%s': %d variables have that name", name, nfound);
        return -1;
    }
    int k = find_var(t, name); /* some files give the varID as the signal name */
    if (k < 0)
        dml_err(t, sig, "check case signal '%s': no variableDef has that name or varID", name);
    return k;
}

static int read_signals(translator *t, xmlNode *list, int want_input, int need_tol, aero_daveml_signal **out)
{
    int n = 0;
    aero_daveml_signal *s = NULL;
    for (xmlNode *c = first_el(list->children); c; c = next_el(c)) {
        if (!is_el(c, "signal")) {
            dml_err(t, c, "<%s> inside <%s> (only <signal>)", el_name(c), el_name(list));
            continue;
        }
        const char *name = NULL, *varid = NULL, *value = NULL, *tol = NULL;
        for (xmlNode *e = first_el(c->children); e; e = next_el(e)) {
            if (is_el(e, "signalName"))
                name = text_of(t, e);
            else if (is_el(e, "varID") || is_el(e, "signalID"))
                varid = text_of(t, e);
            else if (is_el(e, "signalValue"))
                value = text_of(t, e);
            else if (is_el(e, "tol"))
                tol = text_of(t, e);
            else if (!is_el(e, "signalUnits"))
                dml_err(t, e, "<%s> inside <signal> is not supported", el_name(e));
        }
        if ((!name && !varid) || !value) {
            dml_err(t, c, "<signal> needs a signalName or varID and a signalValue");
            continue;
        }
        aero_daveml_signal sg = {0};
        sg.line = node_line(c);
        sg.var = resolve_signal(t, c, name, varid, want_input);
        if (sg.var < 0)
            continue;
        if (parse_number(value, &sg.value) != 0) {
            dml_err(t, c, "signalValue '%s' is not a finite number", value);
            continue;
        }
        if (tol) {
            if (parse_number(tol, &sg.tol) != 0 || sg.tol < 0) {
                dml_err(t, c, "tol '%s' is not a non-negative number", tol);
                continue;
            }
            sg.has_tol = 1;
        } else if (need_tol) {
            dml_err(t, c, "output signal '%s' has no <tol>", name ? name : varid);
            continue;
        }
        s = xgrow(s, (size_t)(n + 1) * sizeof *s);
        s[n++] = sg;
    }
    *out = s;
    return n;
}

static void collect_checks(translator *t, xmlNode *cd, aero_daveml_info *info)
{
    for (xmlNode *c = first_el(cd->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (!is_el(c, "staticShot")) {
            dml_err(t, c, "<%s> inside <checkData> is not supported (only staticShot)", el_name(c));
            continue;
        }
        aero_daveml_shot shot = {0};
        const char *name = attr(t, c, "name");
        shot.name = xstrdup(name ? name : "");
        for (char *p = shot.name; *p; p++)
            if ((unsigned char)*p < 0x20)
                *p = ' ';
        shot.line = node_line(c);
        for (xmlNode *e = first_el(c->children); e; e = next_el(e)) {
            if (is_documentation(e))
                continue;
            if (is_el(e, "checkInputs") && !shot.in)
                shot.nin = read_signals(t, e, 1, 0, &shot.in);
            else if (is_el(e, "internalValues") && !shot.internal)
                shot.ninternal = read_signals(t, e, 0, 0, &shot.internal);
            else if (is_el(e, "checkOutputs") && !shot.out)
                shot.nout = read_signals(t, e, 0, 1, &shot.out);
            else
                dml_err(t, e, "<%s> inside <staticShot> is not supported", el_name(e));
        }
        for (int k = 0; k < shot.nin; k++) {
            if (t->vars[shot.in[k].var].role != AERO_DML_INPUT) {
                dml_err(t, c, "check case '%s' sets '%s', which the model computes", shot.name,
                        t->vars[shot.in[k].var].varid);
            }
        }
        info->shots = xgrow(info->shots, (size_t)(info->nshot + 1) * sizeof *info->shots);
        info->shots[info->nshot++] = shot;
    }
}

/* ---- libxml2 messages as diagnostics ------------------------------------------------------------------ */
/* A message from inside an entity's replacement text (libxml2 gives it no file) has a line that
 * counts within that text, not the file: it is held back, and said (once, at the file) only if the
 * document itself reports nothing, which it does where the entity is used. Warnings from there are
 * dropped: an element in an entity is parsed apart from the document's namespace declarations, and
 * libxml2 warns about that for every such element. */
static void xml_error(void *ctx, xmlErrorPtr e)
{
    translator *t = ctx;
    if (!e || e->level == XML_ERR_NONE)
        return;
    int in_entity = e->file == NULL;
    if (in_entity && e->level == XML_ERR_WARNING)
        return;
    char msg[512];
    snprintf(msg, sizeof msg, "%s", e->message ? e->message : "XML error");
    size_t n = strlen(msg);
    while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == ' '))
        msg[--n] = '\0';
    aero_loc loc = {t->path, e->line > 0 ? e->line : 0, e->int2 > 0 ? e->int2 : 0};
    if (e->level == XML_ERR_WARNING) {
        aero_warning(t->d, loc, "%s", msg);
        return;
    }
    t->errors++;
    if (in_entity) {
        if (!t->xml_held[0])
            snprintf(t->xml_held, sizeof t->xml_held, "%s", msg);
        return;
    }
    if (strcmp(msg, t->xml_last) == 0 && loc.line == t->xml_last_line)
        return; /* libxml2 says some things twice */
    snprintf(t->xml_last, sizeof t->xml_last, "%s", msg);
    t->xml_last_line = loc.line;
    aero_error(t->d, loc, "%s", msg);
    t->xml_said = 1;
}

/* ---- the entry point ---------------------------------------------------------------------------------- */
void aero_daveml_info_free(aero_daveml_info *info)
{
    if (!info)
        return;
    for (int k = 0; k < info->nvar; k++) {
        free(info->vars[k].varid);
        free(info->vars[k].ident);
        free(info->vars[k].name);
        free(info->vars[k].units);
    }
    free(info->vars);
    for (int k = 0; k < info->nshot; k++) {
        free(info->shots[k].name);
        free(info->shots[k].in);
        free(info->shots[k].out);
        free(info->shots[k].internal);
    }
    free(info->shots);
    free(info->model_name);
    free(info->description);
    memset(info, 0, sizeof *info);
}

/* A description as one line: white space runs become one space, and a long text is cut at a word. */
static char *one_line(const char *s)
{
    size_t n = strlen(s), k = 0;
    char *r = xalloc(n + 4);
    for (const char *p = s; *p; p++) {
        if (isspace((unsigned char)*p) || (unsigned char)*p < 0x20) {
            if (k > 0 && r[k - 1] != ' ')
                r[k++] = ' ';
        } else {
            r[k++] = *p;
        }
    }
    while (k > 0 && r[k - 1] == ' ')
        k--;
    r[k] = '\0';
    if (k > 100) {
        size_t cut = 100;
        while (cut > 40 && r[cut] != ' ')
            cut--;
        strcpy(r + cut, "...");
    }
    return r;
}

static void fill_info(translator *t, xmlNode *root, aero_daveml_info *info)
{
    const char *name = NULL, *desc = NULL;
    for (xmlNode *c = first_el(root->children); c; c = next_el(c)) {
        if (!is_el(c, "fileHeader"))
            continue;
        name = attr(t, c, "name");
        for (xmlNode *e = first_el(c->children); e; e = next_el(e))
            if (is_el(e, "description"))
                desc = text_of(t, e);
    }
    if (!name || !*name) {
        const char *base = strrchr(t->path, '/');
        base = base ? base + 1 : t->path;
        char *b = kstrdup(t, base);
        char *dot = strrchr(b, '.');
        if (dot && dot != b)
            *dot = '\0';
        name = b;
    }
    info->model_name = xstrdup(name);
    info->description = one_line(desc ? desc : "");
    info->nvar = t->nvar;
    info->vars = xalloc((size_t)(t->nvar ? t->nvar : 1) * sizeof *info->vars);
    for (int k = 0; k < t->nvar; k++) {
        info->vars[k] = t->vars[k];
        info->vars[k].varid = xstrdup(t->vars[k].varid);
        info->vars[k].ident = xstrdup(t->vars[k].ident);
        info->vars[k].name = xstrdup(t->vars[k].name);
        info->vars[k].units = xstrdup(t->vars[k].units);
    }
}

/* External entities and external parameter entities are never read: a DAVE-ML file is read as the
 * bytes that were checked and hashed, and entity substitution (XML_PARSE_NOENT, for the internal
 * entities a file may declare) must not turn into reading other files (XXE). */
static xmlParserInputPtr refuse_external(const char *url, const char *id, xmlParserCtxtPtr ctxt)
{
    translator *t = ctxt ? ctxt->_private : NULL;
    if (t) {
        /* An entity is loaded through a context of its own: the document's says where. */
        xmlParserCtxtPtr doc = t->xml_ctxt;
        aero_loc loc = {t->path, doc && doc->input ? doc->input->line : 0, 0};
        aero_error(t->d, loc, "external entity '%s' is not read: a DAVE-ML file must be "
                   "self-contained (internal entities are substituted)", url ? url : id ? id : "");
        t->errors++;
    }
    return NULL;
}

/* The parsed document, or NULL after a reported error (libxml2's own messages go to t->d). The
 * bytes are copied with old-Mac line ends (a CR alone) made LF: XML reads them as line ends, but
 * libxml2 counts lines by LF only, and messages need the right line. */
static xmlDoc *read_document(translator *t, aero_loc file_loc, const char *data, size_t len)
{
    aero_diag *d = t->d;
    if (len > INT32_MAX) {
        aero_error(d, (aero_loc){NULL, 0, 0}, "%s: %s", t->path, fe_read_problem(FE_READ_TOO_LARGE));
        t->errors++;
        return NULL;
    }
    char *buf = xalloc(len + 1);
    memcpy(buf, data, len);
    for (size_t k = 0; k < len; k++)
        if (buf[k] == '\r' && (k + 1 == len || buf[k + 1] != '\n'))
            buf[k] = '\n';
    xmlDoc *doc = NULL;
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    if (ctxt) {
        ctxt->_private = t;
        t->xml_ctxt = ctxt;
        xmlExternalEntityLoader saved = xmlGetExternalEntityLoader();
        xmlSetExternalEntityLoader(refuse_external);
        xmlSetStructuredErrorFunc(t, xml_error);
        /* NOENT substitutes internal entities; libxml2's entity-amplification checks stay on (no
         * XML_PARSE_HUGE), so a "billion laughs" file is refused; no DTD is loaded (no DTDLOAD),
         * and NONET keeps the network out whatever happens. */
        doc = xmlCtxtReadMemory(ctxt, buf, (int)len, t->path, NULL,
                                XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOENT);
        xmlSetStructuredErrorFunc(NULL, NULL);
        xmlSetExternalEntityLoader(saved);
        xmlFreeParserCtxt(ctxt);
        t->xml_ctxt = NULL;
    }
    free(buf);
    if (t->xml_held[0] && !t->xml_said)
        aero_error(d, file_loc, "%s (in the replacement text of an entity)", t->xml_held);
    if (doc && t->errors) { /* an external entity was refused: the document is not whole */
        xmlFreeDoc(doc);
        doc = NULL;
    }
    if (!doc) {
        if (!t->errors) {
            aero_error(d, file_loc, "cannot parse the DAVE-ML file");
            t->errors++;
        }
        return NULL;
    }
    return doc;
}

/* Every definition of the file, each variable's role decided; returns its checkData (or NULL). */
static xmlNode *collect_definitions(translator *t, xmlNode *root)
{
    /* Pass 1: variables and breakpoint sets; pass 2: tables (also those written inside functions, so
     * griddedTableRefs resolve whatever the order); pass 3: functions. */
    xmlNode *checks = NULL;
    for (xmlNode *c = first_el(root->children); c; c = next_el(c)) {
        if (is_el(c, "variableDef"))
            collect_variable(t, c);
        else if (is_el(c, "breakpointDef"))
            collect_breakpoints(t, c);
        else if (is_el(c, "checkData"))
            checks = c;
        else if (!is_el(c, "fileHeader") && !is_el(c, "griddedTableDef") &&
                 !is_el(c, "ungriddedTableDef") && !is_el(c, "function"))
            dml_err(t, c, "<%s> is not a DAVE-ML element aerolin knows", el_name(c));
    }
    for (xmlNode *c = first_el(root->children); c; c = next_el(c)) {
        xmlNode *gt = NULL;
        if (is_el(c, "griddedTableDef")) {
            gt = c;
        } else if (is_el(c, "ungriddedTableDef")) {
            reject_ungridded(t, c);
        } else if (is_el(c, "function")) {
            for (xmlNode *e = first_el(c->children); e; e = next_el(e))
                if (is_el(e, "functionDefn") && is_el(first_el(e->children), "griddedTableDef"))
                    gt = first_el(e->children);
        }
        if (!gt)
            continue;
        const char *id = attr(t, gt, "gtID");
        if (!id || !*id) {
            dml_err(t, gt, "<griddedTableDef> without a gtID");
            continue;
        }
        if (find_table(t, id) >= 0) {
            dml_err(t, gt, "a second griddedTableDef with gtID '%s'", id);
            continue;
        }
        collect_table(t, gt, id, make_ident(t, id, NULL));
    }
    for (xmlNode *c = first_el(root->children); c; c = next_el(c))
        if (is_el(c, "function"))
            collect_function(t, c);

    for (int k = 0; k < t->nvar; k++)
        t->vars[k].role = t->vx[k].math || t->vx[k].fn >= 0 ? AERO_DML_COMPUTED : AERO_DML_INPUT;
    return checks;
}

/* The including model's bindings: each names an input variable, once. */
static void bind_inputs(translator *t, int nbind, const char *const *bind_names,
                        const char *const *bind_exprs, const aero_loc *bind_loc, aero_loc file_loc)
{
    aero_diag *d = t->d;
    const char *path = t->path;
    for (int b = 0; b < nbind; b++) {
        aero_loc loc = bind_loc ? *bind_loc : file_loc;
        int k = find_var(t, bind_names[b]);
        if (k < 0) {
            aero_error(d, loc, "'%s' is not a variable of %s", bind_names[b], path);
            t->errors++;
        } else if (t->vars[k].role != AERO_DML_INPUT) {
            aero_error(d, loc, "'%s' is computed by %s, so it cannot be bound", bind_names[b], path);
            aero_loc l = {path, t->vars[k].line, 0};
            aero_note(d, l, "'%s' is declared here", bind_names[b]);
            t->errors++;
        } else if (t->vx[k].binding) {
            aero_error(d, loc, "'%s' is bound twice", bind_names[b]);
            t->errors++;
        } else {
            t->vx[k].binding = bind_exprs[b];
        }
    }
}

/* The text: breakpoint sets, tables, then one definition per variable. */
static void write_text(translator *t, const aero_loc *bind_loc)
{
    for (int b = 0; b < t->nbp; b++) {
        dml_bp *bp = &t->bps[b];
        emit_list(t, node_line(bp->node), kprintf(t, "breakpoints %s = ", bp->ident), bp->v, bp->n, 12);
    }
    for (int k = 0; k < t->ntable; k++) {
        dml_table *tb = &t->tables[k];
        if (tb->nvariant == 0) {
            /* not used by any function: still part of the file, written with the defaults */
            dml_fn none = {0};
            none.table = k;
            none.nargs = tb->nbp;
            none.args = keep(t, xalloc((size_t)tb->nbp * sizeof *none.args));
            choose_variant(t, &none);
        }
        for (int v = 0; v < tb->nvariant; v++)
            emit_table(t, tb, &tb->variants[v]);
    }
    /* dependencies first, otherwise in file order: the text reads top-down */
    int *state = xalloc((size_t)(t->nvar ? t->nvar : 1) * sizeof *state);
    for (int k = 0; k < t->nvar; k++)
        emit_in_order(t, k, state, bind_loc);
    free(state);
}

/* Everything the translator holds but its text and line map. */
static void free_translator(translator *t)
{
    for (int k = 0; k < t->ntable; k++)
        free(t->tables[k].variants);
    free(t->vars);
    free(t->vx);
    free(t->bps);
    free(t->tables);
    free(t->fns);
    free(t->names);
    free(t->name_lines);
    free(t->ungridded);
    for (int k = 0; k < t->npool; k++)
        free(t->pool[k]);
    free(t->pool);
}

/* info_only: collect and check the definitions and read the check cases, but write no text. */
static int run(const char *path, const char *data, size_t len, const char *prefix, int nbind,
               const char *const *bind_names, const char *const *bind_exprs,
               const aero_loc *bind_loc, aero_diag *d, char **text, int **lines, int *nlines,
               aero_daveml_info *info, int info_only)
{
    translator tr = {0}, *t = &tr;
    t->info_only = info_only;
    t->path = path;
    t->prefix = prefix;
    t->d = d;
    *text = NULL;
    *lines = NULL;
    *nlines = 0;
    if (info)
        memset(info, 0, sizeof *info);
    aero_loc file_loc = {path, 0, 0};
    if (!prefix || !valid_ident(prefix)) {
        aero_error(d, bind_loc ? *bind_loc : file_loc,
                   "'%s' cannot prefix the names of a DAVE-ML file: it must be an identifier (letters, "
                   "digits and single '_', starting with a letter, not ending with '_')",
                   prefix ? prefix : "");
        return -1;
    }

    char *own = NULL;
    xmlDoc *doc = NULL;
    if (!data) {
        fe_read_status st = fe_read_input(path, &own, &len);
        if (st == FE_READ_OPEN || st == FE_READ_IO)
            aero_error(d, file_loc, "cannot read the DAVE-ML file: %s", strerror(errno));
        else if (st != FE_READ_OK)
            aero_error(d, (aero_loc){NULL, 0, 0}, "%s: %s", path, fe_read_problem(st));
        if (st != FE_READ_OK) {
            t->errors++;
            goto done;
        }
        data = own;
    }
    doc = read_document(t, file_loc, data, len);
    free(own);
    if (!doc)
        goto done;
    xmlNode *root = xmlDocGetRootElement(doc);
    if (!is_el(root, "DAVEfunc")) {
        dml_err(t, root, "not a DAVE-ML file: the root element is <%s>, not <DAVEfunc>",
                root ? el_name(root) : "(none)");
        goto done;
    }
    xmlNode *checks = collect_definitions(t, root);
    bind_inputs(t, nbind, bind_names, bind_exprs, bind_loc, file_loc);

    for (int f = 0; f < t->nfn; f++)
        if (t->fns[f].table >= 0)
            choose_variant(t, &t->fns[f]);
    if (!info_only)
        write_text(t, bind_loc);

    if (info) {
        fill_info(t, root, info);
        if (checks)
            collect_checks(t, checks, info);
    }

done:
    if (doc)
        xmlFreeDoc(doc);
    free_translator(t);
    if (t->errors) {
        free(t->out.s);
        free(t->lines);
        if (info)
            aero_daveml_info_free(info);
        return -1;
    }
    if (info_only) {
        free(t->out.s);
        free(t->lines);
        return 0;
    }
    *text = t->out.s ? t->out.s : xstrdup("");
    *lines = t->lines ? t->lines : xalloc(sizeof(int));
    *nlines = t->nlines;
    return 0;
}

int aero_daveml_translate(const char *path, const char *prefix, int nbind,
                          const char *const *bind_names, const char *const *bind_exprs,
                          const aero_loc *bind_loc, aero_diag *d, char **text, int **lines,
                          int *nlines, aero_daveml_info *info)
{
    return run(path, NULL, 0, prefix, nbind, bind_names, bind_exprs, bind_loc, d, text, lines, nlines,
               info, 0);
}

int aero_daveml_translate_data(const char *path, const char *data, size_t len, const char *prefix,
                               int nbind, const char *const *bind_names,
                               const char *const *bind_exprs, const aero_loc *bind_loc,
                               aero_diag *d, char **text, int **lines, int *nlines)
{
    return run(path, data, len, prefix, nbind, bind_names, bind_exprs, bind_loc, d, text, lines,
               nlines, NULL, 0);
}

int aero_daveml_read_info(const char *path, aero_diag *d, aero_daveml_info *info)
{
    char *text = NULL;
    int *lines = NULL, nlines = 0;
    return run(path, NULL, 0, "dml", 0, NULL, NULL, NULL, d, &text, &lines, &nlines, info, 1);
}
