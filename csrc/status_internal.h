/* Field checks of the validate functions (not installed, not part of the API), defined once in
 * status_check.c: out of line, each check costs a call where it is used instead of a copy of its
 * comparisons (the validate functions are most of a firmware image's start-up code).
 * Each checks one value against one rule and, when it fails, records the field in the detail
 * (auvmpc_refuse) and returns the status the caller reports; on success the detail is left
 * alone. A validate
 * function calls them field by field in declaration order and ends with auvmpc_accept(). */
#ifndef AUVMPC_STATUS_INTERNAL_H
#define AUVMPC_STATUS_INTERNAL_H

#include "internal.h"

/* A real field: NON_FINITE unless finite, then OUT_OF_DOMAIN unless it obeys @p rule
 * (AUVMPC_RULE_FINITE: no further rule; POSITIVE, NON_NEGATIVE, NON_POSITIVE; CLOSED_RANGE
 * [low, high]; OPEN_RANGE (low, high); LEFT_OPEN_RANGE (low, high]). */
auvmpc_status auvmpc_check_real(auvmpc_status_detail *detail, int field, int index,
                                auvmpc_real value, int rule, auvmpc_real low,
                                auvmpc_real high);

/* An integer field in [low, high]; @p status is what the caller reports when it is not. */
auvmpc_status auvmpc_check_count(auvmpc_status_detail *detail, auvmpc_status status,
                                 int field, int value, int low, int high);

/* A 0/1 flag: INVALID_ARGUMENT otherwise. */
auvmpc_status auvmpc_check_flag(auvmpc_status_detail *detail, int field, int value);

/* An enumerated field (an int holding one of @p count named constants 0..count-1):
 * INVALID_ARGUMENT otherwise. */
auvmpc_status auvmpc_check_known(auvmpc_status_detail *detail, int field, int value,
                                 int count);

/* ---- table-driven checks ------------------------------------------------------------------
 * A run of fields of one struct, each checked by one of the helpers above, as a const table
 * walked by auvmpc_check_fields: one loop and a few bytes per field instead of a call with its
 * arguments per field. Same statuses and detail as the helper calls it replaces. */

/* kind of an entry: a real rule without a range (AUVMPC_RULE_FINITE, POSITIVE, NON_NEGATIVE,
 * NON_POSITIVE: auvmpc_check_real, index -1; with low > 1, an array of low reals checked in
 * order, each with its index), or one of these for an int field. */
#define AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN 0xf0u /* auvmpc_check_count [low, high], OUT_OF_DOMAIN */
#define AUVMPC_CHECK_COUNT_INVALID 0xf1u       /* auvmpc_check_count [low, high], INVALID_ARG. */
#define AUVMPC_CHECK_FLAG 0xf2u                /* auvmpc_check_flag */
#define AUVMPC_CHECK_KNOWN 0xf3u               /* auvmpc_check_known, high = the count */

typedef struct auvmpc_field_check {
    unsigned short offset; /* offsetof the field in the struct */
    unsigned char field;   /* AUVMPC_FIELD_* */
    unsigned char kind;    /* see above */
    short low, high;       /* an int field's range */
} auvmpc_field_check;

/* The entry count of a table. */
#define AUVMPC_CHECKS(table) ((int)(sizeof(table) / sizeof((table)[0])))

/* The checks of @p count entries on @p object in table order; the first refusal is returned
 * (and recorded in @p detail), OK if none. */
auvmpc_status auvmpc_check_fields(auvmpc_status_detail *detail, const void *object,
                                  const auvmpc_field_check *checks, int count);

#endif /* AUVMPC_STATUS_INTERNAL_H */
