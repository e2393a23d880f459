/* The checks every module makes of its arguments: the finiteness of a vector, the
 * field checks every validate function is made of (both in core_internal.h), and the record of a
 * refusal in the caller's auvmpc_status_detail. */
#include "core_internal.h"

/* 1 if every one of the @p count values passes AUVMPC_ISFINITE. */
int auvmpc_all_finite(const auvmpc_real *values, int count)
{
    int i;
    for (i = 0; i < count; ++i) {
        if (!AUVMPC_ISFINITE(values[i])) {
            return 0;
        }
    }
    return 1;
}

/* Records the first refused field of a validation in @p detail (may be NULL) and returns
 * @p status, so that a validate function reads `return auvmpc_refuse(...)`. */
auvmpc_status auvmpc_refuse(auvmpc_status_detail *detail, auvmpc_status status,
                            int field, int rule, int index, auvmpc_real low,
                            auvmpc_real high)
{
    if (detail != NULL) {
        detail->field = field;
        detail->rule = rule;
        detail->index = index;
        detail->low = low;
        detail->high = high;
    }
    return status;
}

/* Marks a validation as passed. */
auvmpc_status auvmpc_accept(auvmpc_status_detail *detail)
{
    return auvmpc_refuse(detail, AUVMPC_STATUS_OK, AUVMPC_FIELD_NONE, AUVMPC_RULE_NONE, -1,
                         AUVMPC_R(0.0), AUVMPC_R(0.0));
}

/* A real field: NON_FINITE unless finite, then OUT_OF_DOMAIN unless it obeys @p rule
 * (AUVMPC_RULE_FINITE: no further rule; POSITIVE, NON_NEGATIVE, NON_POSITIVE; CLOSED_RANGE
 * [low, high]; OPEN_RANGE (low, high); LEFT_OPEN_RANGE (low, high]). */
auvmpc_status auvmpc_check_real(auvmpc_status_detail *detail, int field, int index,
                                auvmpc_real value, int rule, auvmpc_real low,
                                auvmpc_real high)
{
    int ok;
    if (!AUVMPC_ISFINITE(value)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_NON_FINITE, field, AUVMPC_RULE_FINITE, index,
                             AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    switch (rule) {
    case AUVMPC_RULE_POSITIVE: ok = value > AUVMPC_R(0.0); break;
    case AUVMPC_RULE_NON_NEGATIVE: ok = value >= AUVMPC_R(0.0); break;
    case AUVMPC_RULE_NON_POSITIVE: ok = value <= AUVMPC_R(0.0); break;
    case AUVMPC_RULE_CLOSED_RANGE: ok = value >= low && value <= high; break;
    case AUVMPC_RULE_OPEN_RANGE: ok = value > low && value < high; break;
    case AUVMPC_RULE_LEFT_OPEN_RANGE: ok = value > low && value <= high; break;
    default: ok = 1; break;
    }
    if (ok) {
        return AUVMPC_STATUS_OK;
    }
    if (rule != AUVMPC_RULE_CLOSED_RANGE && rule != AUVMPC_RULE_OPEN_RANGE &&
        rule != AUVMPC_RULE_LEFT_OPEN_RANGE) {
        low = AUVMPC_R(0.0);
        high = AUVMPC_R(0.0);
    }
    return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN, field, rule, index, low, high);
}

/* An integer field in [low, high]; @p status is what the caller reports when it is not. */
auvmpc_status auvmpc_check_count(auvmpc_status_detail *detail, auvmpc_status status,
                                 int field, int value, int low, int high)
{
    if (value >= low && value <= high) {
        return AUVMPC_STATUS_OK;
    }
    return auvmpc_refuse(detail, status, field, AUVMPC_RULE_CLOSED_RANGE, -1, (auvmpc_real)low,
                         (auvmpc_real)high);
}

/* A 0/1 flag: INVALID_ARGUMENT otherwise. */
auvmpc_status auvmpc_check_flag(auvmpc_status_detail *detail, int field, int value)
{
    if (value == 0 || value == 1) {
        return AUVMPC_STATUS_OK;
    }
    return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, field, AUVMPC_RULE_FLAG, -1,
                         AUVMPC_R(0.0), AUVMPC_R(0.0));
}

/* An enumerated field (an int holding one of @p count named constants 0..count-1):
 * INVALID_ARGUMENT otherwise. */
auvmpc_status auvmpc_check_known(auvmpc_status_detail *detail, int field, int value,
                                 int count)
{
    if (value >= 0 && value < count) {
        return AUVMPC_STATUS_OK;
    }
    return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, field, AUVMPC_RULE_KNOWN_VALUE,
                         -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
}

auvmpc_status auvmpc_check_fields(auvmpc_status_detail *detail, const void *object,
                                  const auvmpc_field_check *checks, int count)
{
    int i;
    for (i = 0; i < count; ++i) {
        const auvmpc_field_check *c = &checks[i];
        const char *at = (const char *)object + c->offset;
        auvmpc_status status;
        switch (c->kind) {
        case AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN:
        case AUVMPC_CHECK_COUNT_INVALID:
            status = auvmpc_check_count(detail,
                                        c->kind == AUVMPC_CHECK_COUNT_INVALID
                                            ? AUVMPC_STATUS_INVALID_ARGUMENT
                                            : AUVMPC_STATUS_OUT_OF_DOMAIN,
                                        c->field, *(const int *)(const void *)at, c->low,
                                        c->high);
            break;
        case AUVMPC_CHECK_FLAG:
            status = auvmpc_check_flag(detail, c->field, *(const int *)(const void *)at);
            break;
        case AUVMPC_CHECK_KNOWN:
            status = auvmpc_check_known(detail, c->field, *(const int *)(const void *)at, c->high);
            break;
        default: {
            /* low > 1: an array of that many reals, each with its component index */
            const auvmpc_real *values = (const auvmpc_real *)(const void *)at;
            const int n = c->low > 1 ? c->low : 1;
            int j;
            status = AUVMPC_STATUS_OK;
            for (j = 0; j < n && status == AUVMPC_STATUS_OK; ++j) {
                status = auvmpc_check_real(detail, c->field, n > 1 ? j : -1, values[j], c->kind,
                                           AUVMPC_R(0.0), AUVMPC_R(0.0));
            }
            break;
        }
        }
        if (status != AUVMPC_STATUS_OK) {
            return status;
        }
    }
    return AUVMPC_STATUS_OK;
}
