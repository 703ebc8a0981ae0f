/* test_alloc.c - per-point functions allocate nothing: counted through the allocator hook and malloc wrappers. */
#include "aerolin.h"
#include "rt_test.h"
#include "toy_model.h"

#include <stdlib.h>

/* Linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc: every call the
 * runtime's objects make to these lands here. */
void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);

static long libc_allocations;

void *__wrap_malloc(size_t size)
{
    libc_allocations++;
    return __real_malloc(size);
}

void *__wrap_calloc(size_t n, size_t size)
{
    libc_allocations++;
    return __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t size)
{
    libc_allocations++;
    return __real_realloc(p, size);
}

typedef struct counter {
    long allocations, frees, live;
    long fail_after; /* -1: never fail */
} counter;

static void *counting_alloc(void *ud, void *ptr, size_t size)
{
    counter *c = ud;
    if (size == 0) {
        if (ptr) {
            c->frees++;
            c->live--;
        }
        free(ptr);
        return NULL;
    }
    if (c->fail_after >= 0 && c->allocations >= c->fail_after)
        return NULL;
    c->allocations++;
    c->live++;
    return malloc(size);
}

static void test_no_allocation_per_point(void)
{
    counter c = {0, 0, 0, -1};
    int status = -1;
    aerolin_ws *ws = aerolin_ws_create_ex(&toy_model, counting_alloc, &c, &status, NULL, 0);
    EXPECT(ws && status == AEROLIN_OK, "created");
    if (!ws)
        return;
    EXPECT(c.allocations >= 1 && c.allocations <= 2, "one block (+ the handle): %ld",
           c.allocations);
    long hook_before = c.allocations, libc_before = libc_allocations;
    aerolin_check_options opts;
    aerolin_check_options_init(&opts);
    aerolin_linear lin;
    aerolin_numjac nj;
    aerolin_check_report rep;
    int failures = 0;
    /* a small sweep over points, exercising every per-point path, including errors */
    for (int k = 0; k < 200; k++) {
        failures += aerolin_ws_use_point(ws, k % 2 ? "cruise" : "slow") != AEROLIN_OK;
        failures += aerolin_ws_set(ws, "de", -0.1 + 0.001 * k) != AEROLIN_OK;
        failures += aerolin_ws_set_assignment(ws, "Zqd = 2.5") != AEROLIN_OK;
        failures += aerolin_linearize(ws, &lin) != AEROLIN_OK;
        failures += aerolin_numeric_jacobians(ws, lin.x, lin.xd, lin.u, lin.p, &nj) != AEROLIN_OK;
        failures += aerolin_check_point(ws, lin.x, lin.xd, lin.u, lin.p, &opts, &rep) != AEROLIN_OK;
        /* error paths format messages; they must not allocate either */
        failures += aerolin_ws_set(ws, "nope", 1.0) != AEROLIN_ERR_UNKNOWN;
        failures += aerolin_ws_use_point(ws, "nope") != AEROLIN_ERR_UNKNOWN;
    }
    aerolin_check_summary sum;
    opts.samples = 2;
    failures += aerolin_check_model(ws, &opts, NULL, &sum) != AEROLIN_OK;
    EXPECT(failures == 0, "%d calls failed; last message: %s", failures, aerolin_ws_message(ws));
    EXPECT(c.allocations == hook_before, "hook allocations during the sweep: %ld",
           c.allocations - hook_before);
    EXPECT(libc_allocations == libc_before, "malloc/calloc/realloc calls during the sweep: %ld",
           libc_allocations - libc_before);
    aerolin_ws_free(ws);
    EXPECT(c.live == 0 && c.frees == c.allocations, "everything freed (live %ld)", c.live);
}

static void test_out_of_memory(void)
{
    for (long fail = 0; fail < 2; fail++) {
        counter c = {0, 0, 0, fail};
        int status = 0;
        char err[128] = "";
        aerolin_ws *ws = aerolin_ws_create_ex(&toy_model, counting_alloc, &c, &status, err,
                                              sizeof err);
        EXPECT(ws == NULL && status == AEROLIN_ERR_NOMEM, "allocation %ld fails: NOMEM", fail);
        EXPECT_CONTAINS(err, "out of memory");
        EXPECT(c.live == 0, "nothing leaked after failure %ld", fail);
    }
}

/* The wrappers are live: the default allocator's malloc is seen. */
static void test_wrappers_active(void)
{
    long before = libc_allocations;
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT(ws && libc_allocations > before, "malloc wrapper counts the runtime's calls (%ld)",
           libc_allocations - before);
    aerolin_ws_free(ws);
}

int main(void)
{
    test_wrappers_active();
    test_no_allocation_per_point();
    test_out_of_memory();
    return rt_test_finish();
}
