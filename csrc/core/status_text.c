/* Inspection: the text of field and rule codes. Kept apart from the validate functions so that
 * a firmware image that never prints them links none of these strings. */
#include "auvmpc/status.h"

#define AUVMPC_NAME_ENTRY_(code, text) text,

const char *auvmpc_status_field_name(int field)
{
    static const char *const names[AUVMPC_FIELD_COUNT] = {AUVMPC_FIELD_LIST(AUVMPC_NAME_ENTRY_)};
    if (field < 0 || field >= (int)AUVMPC_FIELD_COUNT) {
        return "unknown";
    }
    return names[field];
}

const char *auvmpc_status_rule_text(int rule)
{
    static const char *const texts[AUVMPC_RULE_COUNT] = {AUVMPC_RULE_LIST(AUVMPC_NAME_ENTRY_)};
    if (rule < 0 || rule >= (int)AUVMPC_RULE_COUNT) {
        return "unknown";
    }
    return texts[rule];
}
