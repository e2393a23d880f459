/* The status names and the detail's texts (status.h): every status, field and rule code has
 * its own text, in the form its header gives. */
#include <string.h>

#include "auvmpc/status.h"
#include "check.h"
#include "fixture.h"

/* 1 when the @p n strings of @p name(0..n-1) are pairwise different. */
static int all_different(const char *(*name)(int), int first, int n)
{
    int i, j;
    for (i = first; i < n; ++i) {
        for (j = first; j < i; ++j) {
            if (strcmp(name(i), name(j)) == 0) {
                return 0;
            }
        }
    }
    return 1;
}

static const char *status_name(int status)
{
    return auvmpc_status_name((auvmpc_status)status);
}

static void test_status_names(void)
{
    int i;
    CHECK(strcmp(auvmpc_status_name(AUVMPC_STATUS_OK), "ok") == 0);
    CHECK(strcmp(auvmpc_status_name(AUVMPC_STATUS_NON_FINITE), "non_finite") == 0);
    for (i = 0; i < (int)AUVMPC_STATUS_COUNT; ++i) {
        CHECK(strlen(status_name(i)) > 0 && strcmp(status_name(i), "unknown") != 0);
    }
    CHECK(all_different(status_name, 0, (int)AUVMPC_STATUS_COUNT));
}

/* Fields are "module.field" (NONE is ""); rules are texts of their own. */
static void test_detail_texts(void)
{
    int i;
    CHECK(strcmp(auvmpc_status_field_name(AUVMPC_FIELD_NONE), "") == 0);
    CHECK(strcmp(auvmpc_status_field_name(AUVMPC_FIELD_CGMRES_HORIZON_STEPS),
                 "cgmres.horizon_steps") == 0);
    for (i = 1; i < AUVMPC_FIELD_COUNT; ++i) {
        CHECK(strchr(auvmpc_status_field_name(i), '.') != NULL);
    }
    CHECK(all_different(auvmpc_status_field_name, 1, AUVMPC_FIELD_COUNT));
    for (i = 1; i < AUVMPC_RULE_COUNT; ++i) {
        CHECK(strlen(auvmpc_status_rule_text(i)) > 0 &&
              strcmp(auvmpc_status_rule_text(i), "unknown") != 0);
    }
    CHECK(all_different(auvmpc_status_rule_text, 1, AUVMPC_RULE_COUNT));
}

int main(void)
{
    test_status_names();
    test_detail_texts();
    return check_report("test_status");
}
