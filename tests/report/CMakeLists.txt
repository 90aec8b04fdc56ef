guidesim_test(report_test SOURCES report_test.cpp LIBS guidesim_report)
# guidesim report end to end on shipped scenes.
guidesim_test(report_cli_test SOURCES report_cli_test.cpp LIBS guidesim_core)
add_dependencies(report_cli_test guidesim)
# report.html in Debian's chromium, headless (scripts/install-deps.sh installs it).
guidesim_test(report_browser_test SOURCES report_browser_test.cpp LIBS guidesim_io LABELS client)
add_dependencies(report_browser_test guidesim)
