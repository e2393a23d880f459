/* The autopilot's settings (autopilot.h): what each preset turns on, and the parts validated
 * with the whole. Its flight is tested end to end: Table 2 (test_mission.c), faults
 * (test_faults.c), hours (test_long_mission.c), determinism (test_determinism.c); its
 * argument refusals with the others' (test_arguments_mission.c). */
#include "auvmpc/autopilot.h"
#include "check.h"
#include "fixture.h"

/* The presets: the default filters its measurements, the paper does not; the navigation
 * settings are validated with the autopilot's. */
static void test_navigation_presets(void)
{
    auvmpc_autopilot_settings s;
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s),
                 AUVMPC_STATUS_OK);
    CHECK(s.navigation.enabled == 1);
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_LOS, &s),
                 AUVMPC_STATUS_OK);
    CHECK(s.navigation.enabled == 0);
    s.navigation.sigma_heading = AUVMPC_R(-1.0);
    {
        auvmpc_status_detail d;
        CHECK_STATUS(auvmpc_autopilot_settings_validate(&s, &d), AUVMPC_STATUS_OUT_OF_DOMAIN);
        CHECK(d.field == AUVMPC_FIELD_NAVIGATION_SIGMA_HEADING);
    }
}


int main(void)
{
    test_navigation_presets();
    return check_report("test_autopilot");
}
