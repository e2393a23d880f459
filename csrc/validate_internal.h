/* Field checks of the validate functions (not installed, not part of the API), defined once in
 * validate.c: out of line, each check costs a call where it is used instead of a copy of its
 * comparisons (the validate functions are most of a firmware image's start-up code).
 * Each checks one value against one rule and, when it fails, records the field in the detail (auvmpc_refuse)
 * and returns the status the caller reports; on success the detail is left alone. A validate
 * function calls them field by field in declaration order and ends with auvmpc_accept(). */
#ifndef AUVMPC_VALIDATE_INTERNAL_H
#define AUVMPC_VALIDATE_INTERNAL_H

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

#endif /* AUVMPC_VALIDATE_INTERNAL_H */
