/* test_emit.c - the generator as a process: byte-identical output across runs, untouched unchanged files, no partial output.
 *
 * usage: test_emit BE_GEN TEMPLATE_DIR SCRATCH_DIR   (run from the source tree)
 * Each generation runs be_gen in its own process (ASLR on), with different
 * heap layouts (--jitter), as GiNaC's term order follows addresses.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <nettle/sha2.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "be_check.h"

static const char *be_gen, *templates, *scratch;

static int run(const char *model, const char *out, const char *tdir, const char *extra1,
               const char *extra2)
{
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0) dup2(devnull, 2); /* expected failures stay quiet */
        const char *argv[8] = {be_gen, model, out, tdir, extra1, extra2, NULL, NULL};
        execv(be_gen, (char *const *)argv);
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) < 0) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    fclose(f);
    if (s) s[n] = '\0';
    if (len) *len = (size_t)n;
    return s;
}

static int same_file(const char *a, const char *b)
{
    size_t la, lb;
    char *x = slurp(a, &la), *y = slurp(b, &lb);
    int same = x && y && la == lb && !memcmp(x, y, la);
    free(x);
    free(y);
    return same;
}

static void path(char *out, size_t n, const char *dir, const char *file)
{
    snprintf(out, n, "%s/%s", dir, file);
}

static void fresh_dir(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", scratch, name);
    mkdir(scratch, 0777);
    mkdir(out, 0777);
    DIR *d = opendir(out);
    struct dirent *e;
    char p[1024];
    while (d && (e = readdir(d)))
        if (e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))) {
            path(p, sizeof p, out, e->d_name);
            unlink(p);
        }
    if (d) closedir(d);
}

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    if (d) closedir(d);
    return n;
}

static void sha256_hex(const char *data, size_t len, char *hex)
{
    struct sha256_ctx c;
    uint8_t dg[SHA256_DIGEST_SIZE];
    sha256_init(&c);
    sha256_update(&c, len, (const uint8_t *)data);
    sha256_digest(&c, SHA256_DIGEST_SIZE, dg);
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++) snprintf(hex + 2 * i, 3, "%02x", dg[i]);
}

/* An absolute path written relative to the working directory (../../x). */
static void relative_to_cwd(const char *abs, char *out, size_t n)
{
    char cwd[1024];
    out[0] = '\0';
    if (!getcwd(cwd, sizeof cwd)) return;
    size_t len = 0;
    for (const char *p = cwd; *p; p++)
        if (*p == '/' && p[1]) len += (size_t)snprintf(out + len, n - len, "../");
    snprintf(out + len, n - len, "%s", abs + 1);
}

/* runs (at most 5) generations of model, each in its own process. */
static void test_determinism(const char *model, const char *name, int runs)
{
    static const char *jitter[5] = {"0", "37", "501", "2000", "13"};
    char dirs[5][512], a[1024], b[1024], file[300];
    for (int i = 0; i < runs; i++) {
        char sub[64];
        snprintf(sub, sizeof sub, "det_%s_%d", name, i);
        fresh_dir(dirs[i], sizeof dirs[i], sub);
        /* Run 2 names its output directory relatively: the output directory
         * must not show in the content. */
        char rel[1024] = "";
        if (i == 2) relative_to_cwd(dirs[i], rel, sizeof rel);
        CHECK(run(model, i == 2 ? rel : dirs[i], templates, "--jitter", jitter[i]) == 0);
    }
    static const char *exts[2] = {".c", ".h"};
    for (int e = 0; e < 2; e++) {
        snprintf(file, sizeof file, "%s%s", name, exts[e]);
        for (int i = 1; i < runs; i++) {
            path(a, sizeof a, dirs[0], file);
            path(b, sizeof b, dirs[i], file);
            int same = same_file(a, b);
            CHECK(same);
            if (!same) fprintf(stderr, "differ: %s %s\n", a, b);
        }
    }
    /* aerolin_model.h is the template's, verbatim. */
    path(a, sizeof a, dirs[0], "aerolin_model.h");
    path(b, sizeof b, templates, "aerolin_model.h");
    CHECK(same_file(a, b));

    /* The banner: version, the model as given, its hash, DO NOT EDIT, how
     * to regenerate; no absolute path anywhere. */
    snprintf(file, sizeof file, "%s.c", name);
    path(a, sizeof a, dirs[0], file);
    char *c = slurp(a, NULL);
    size_t mlen;
    char *text = slurp(model, &mlen);
    char hex[2 * SHA256_DIGEST_SIZE + 1];
    CHECK(c && text);
    if (c && text) {
        sha256_hex(text, mlen, hex);
        char *end = strstr(c, "*/");
        CHECK(end != NULL);
        if (end) *end = '\0';
        CHECK(strstr(c, "DO NOT EDIT") != NULL);
        CHECK(strstr(c, "aerolin 0.") != NULL);
        CHECK(strstr(c, hex) != NULL);
        char regen[600];
        snprintf(regen, sizeof regen, "aerolin gen %s -o DIR", model);
        CHECK(strstr(c, regen) != NULL);
        char from[600];
        snprintf(from, sizeof from, "from %s.", model);
        CHECK(strstr(c, from) != NULL);
        if (end) *end = '*';
        CHECK(strstr(c, scratch) == NULL);
        char cwd[1024];
        CHECK(getcwd(cwd, sizeof cwd) && strstr(c, cwd) == NULL);
        char lit[300];
        snprintf(lit, sizeof lit, "\"%s\"", hex);
        CHECK(strstr(c, lit) != NULL); /* the descriptor's model_sha256 */
    }
    free(c);
    free(text);
}

static void test_rewrite_rules(void)
{
    char dir[512], ref[512], p[1024], q[1024];
    fresh_dir(dir, sizeof dir, "rewrite");
    fresh_dir(ref, sizeof ref, "rewrite_ref");
    CHECK(run("models/navion.aero", dir, templates, "--jitter", "3") == 0);
    CHECK(run("models/navion.aero", ref, templates, NULL, NULL) == 0);

    /* Unchanged content: the file is left alone (same inode, old mtime). */
    path(p, sizeof p, dir, "navion.c");
    struct timespec old[2] = {{1000000000, 0}, {1000000000, 0}};
    CHECK(utimensat(AT_FDCWD, p, old, 0) == 0);
    struct stat before, after;
    CHECK(stat(p, &before) == 0);
    CHECK(run("models/navion.aero", dir, templates, "--jitter", "99") == 0);
    CHECK(stat(p, &after) == 0);
    CHECK(after.st_ino == before.st_ino && after.st_mtime == 1000000000);

    /* Changed content is replaced. */
    FILE *f = fopen(p, "ab");
    CHECK(f != NULL);
    if (f) {
        fputs("/* edited */\n", f);
        fclose(f);
    }
    CHECK(run("models/navion.aero", dir, templates, NULL, NULL) == 0);
    path(q, sizeof q, ref, "navion.c");
    CHECK(same_file(p, q));
    CHECK(count_entries(dir) == 3); /* no temporaries left behind */

    /* A failure leaves the old files untouched and nothing else behind. */
    char broken[512], bp[1024], src[1024];
    fresh_dir(broken, sizeof broken, "broken_templates");
    static const char *names[3] = {"aerolin_model.h", "model.h.in", "model.c.in"};
    for (int i = 0; i < 3; i++) {
        path(src, sizeof src, templates, names[i]);
        path(bp, sizeof bp, broken, names[i]);
        size_t n;
        char *t = slurp(src, &n);
        FILE *w = fopen(bp, "wb");
        if (t && w) {
            fwrite(t, 1, n, w);
            if (i == 2) fputs("%%no_such_slot%%\n", w); /* unknown slot */
        }
        if (w) fclose(w);
        free(t);
    }
    CHECK(utimensat(AT_FDCWD, p, old, 0) == 0);
    CHECK(run("tests/backend/toy.aero", dir, broken, NULL, NULL) != 0);
    CHECK(count_entries(dir) == 3);
    CHECK(same_file(p, q));
    CHECK(stat(p, &after) == 0 && after.st_mtime == 1000000000);
    char none[512];
    fresh_dir(none, sizeof none, "failed_output");
    CHECK(run("tests/backend/toy.aero", none, broken, NULL, NULL) != 0);
    CHECK(count_entries(none) == 0);
    CHECK(run("tests/backend/toy.aero", none, "/nonexistent/templates", NULL, NULL) != 0);
    CHECK(count_entries(none) == 0);
    CHECK(run("tests/backend/toy.aero", none, templates, "--perturb", "no_such_derivative") != 0);
    CHECK(count_entries(none) == 0);
    CHECK(run("tests/backend/toy.aero", "/nonexistent/out", templates, NULL, NULL) != 0);
    CHECK(run("tests/backend/no_such_model.aero", none, templates, NULL, NULL) != 0);
    CHECK(count_entries(none) == 0);
    /* What the printer cannot write correctly is refused, not printed. */
    CHECK(run("tests/backend/bad_constant.aero", none, templates, NULL, NULL) == 1);
    CHECK(count_entries(none) == 0);

    /* Fault injection is stated in the banner. */
    CHECK(run("tests/backend/toy.aero", none, templates, "--perturb", "b_c=0.01") == 0);
    path(p, sizeof p, none, "toy.c");
    char *c = slurp(p, NULL);
    CHECK(c && strstr(c, "FAULT INJECTED") && strstr(c, "--perturb b_c=0.01"));
    free(c);
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: test_emit BE_GEN TEMPLATE_DIR SCRATCH_DIR\n");
        return 2;
    }
    be_gen = argv[1];
    templates = argv[2];
    scratch = argv[3];
    test_determinism("models/navion.aero", "navion", 4);
    test_determinism("tests/backend/toy.aero", "toy", 4);
    /* Chose among three outputs at random before -X had one form in the DAG
     * (5 runs catch that 19 times in 20). */
    test_determinism("tests/backend/atmosphere.aero", "atmosphere", 5);
    test_rewrite_rules();
    return be_summary();
}
