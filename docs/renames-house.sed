# Renames of the house (CHANGELOG.md, "the house"): sed -i -f docs/renames-house.sed your.c
# Run once: the replacements are not idempotent (.adapted.steering_speed holds .steering_speed).
# What the autopilot derives and adapts moved from its top level into ap->adapted and ap->step.
s/\([.>]\)steering_speed\b/\1adapted.steering_speed/g
s/\([.>]\)extension_side\b/\1adapted.extension_side/g
s/\([.>]\)solver_state\b/\1step.solver_state/g
s/\([.>]\)lookahead_min\b/\1settings.guidance.lookahead/g
