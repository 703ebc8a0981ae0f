/* toy_check_main.c - the one-line per-model check program, built for the toy and for its wrong twin. */
#include "aerolin.h"
#include "toy_model.h"

#ifndef TOY_CHECK_MODEL
#define TOY_CHECK_MODEL toy_model
#endif

int main(int argc, char **argv)
{
    return aerolin_check_main(&TOY_CHECK_MODEL, argc, argv);
}
