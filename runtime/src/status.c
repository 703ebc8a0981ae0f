/* status.c - status code names and descriptions, generated from AEROLIN_STATUS_LIST. */
#include "aerolin.h"

const char *aerolin_status_string(int status)
{
    switch (status) {
#define AEROLIN_STATUS_TEXT_(name, code, text) \
    case code:                                 \
        return text;
        AEROLIN_STATUS_LIST(AEROLIN_STATUS_TEXT_)
#undef AEROLIN_STATUS_TEXT_
    default:
        return "unknown status";
    }
}

const char *aerolin_status_name(int status)
{
    switch (status) {
#define AEROLIN_STATUS_NAME_(name, code, text) \
    case code:                                 \
        return #name;
        AEROLIN_STATUS_LIST(AEROLIN_STATUS_NAME_)
#undef AEROLIN_STATUS_NAME_
    default:
        return NULL;
    }
}
