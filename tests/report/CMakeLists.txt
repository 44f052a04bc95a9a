# report.html (scripts/report.py) of a run folder and a campaign folder, opened in headless
# Chromium through the DevTools protocol (browser_check.py): label process (nosan: the programs
# it starts are covered by their own tests under the sanitizers).
add_test(NAME Report.RunAndCampaignReportsOpenCleanlyInChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py
                 --hil-sim $<TARGET_FILE:hil-sim> --hil-campaign $<TARGET_FILE:hil-campaign>)
set_tests_properties(Report.RunAndCampaignReportsOpenCleanlyInChromium PROPERTIES
                     LABELS "process;nosan" TIMEOUT 300)
