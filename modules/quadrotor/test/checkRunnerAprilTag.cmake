# Image-in-the-loop: the runner renders and detects an AprilTag each step (--target apriltag) and flies the NMPC on
# the detections; metrics.json gains detection_rate and detect_ms_median, the log keeps detected vs true pixel.
file(REMOVE_RECURSE ${OUT})
# Without the NMPC's wall-time cap (nmpc_time_cap=1000 s): the verdict does not depend on the machine load.
execute_process(COMMAND ${RUNNER} --scenario stationary --controller nmpc --target apriltag --out ${OUT}
                --set duration=2 --set nmpc_time_cap=1000 --no-plots RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "runner --target apriltag failed: ${rc}")
endif()
file(READ ${OUT}/metrics.json json)
string(JSON target GET "${json}" target)
string(JSON rate GET "${json}" detection_rate)
string(JSON ms GET "${json}" detect_ms_median)
string(JSON nan GET "${json}" nan_commands)
string(JSON vis GET "${json}" visible_fraction)
# The tag (1 m) is 4-20 m ahead and in the image for the whole approach: nearly every frame must be detected.
if(NOT target STREQUAL "apriltag" OR rate LESS 0.9 OR NOT ms GREATER 0 OR NOT nan EQUAL 0 OR vis LESS 0.99)
  message(FATAL_ERROR "unexpected: target=${target} detection_rate=${rate} detect_ms=${ms} nan=${nan} visible=${vis}")
endif()
execute_process(COMMAND ${RUNNER} --scenario stationary --target sonar --out ${OUT}/err --no-plots
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "sonar")
  message(FATAL_ERROR "expected exit code 2 naming 'sonar', got ${rc}: ${err}")
endif()
