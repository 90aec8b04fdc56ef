# The attacker's suite (docs/security.md), label "security": the real binary against planted
# links, devices, FIFOs, forged lists and outputs named onto inputs.
guidesim_test(security_test SOURCES security_test.cpp LIBS guidesim_core LABELS security)
add_dependencies(security_test guidesim)
