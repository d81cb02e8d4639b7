# Standalone test suite (plain GoogleTest). Inside an OpenCV tree ocv_define_module builds the
# same sources against opencv_ts instead.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB mlsd_test_srcs "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(opencv_test_mlsd ${mlsd_test_srcs})
target_link_libraries(opencv_test_mlsd PRIVATE mlsd::mlsd opencv_imgcodecs onnx_proto GTest::GTest)
target_compile_definitions(opencv_test_mlsd PRIVATE
  MLSD_TEST_DATA_DEFAULT="${MLSD_TEST_DATA_PATH}"
  MLSD_MODELS_DEFAULT="${MLSD_MODELS_DIR}")
# Labels: `ctest -L unit` runs the module's own GoogleTest suite only; the other checks below are
# labelled by what they exercise (samples, eval, doc, install, training, slurm, python).
gtest_discover_tests(opencv_test_mlsd DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(TARGET mlsd_detect)
  add_test(NAME Mlsd_Cli.detect_building
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.sh $<TARGET_FILE:mlsd_detect>
                   ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH})
endif()

# mlsd_eval against the official pipeline's figures on the development set
# (shared testdata/wireframe49/README: display and evaluation settings).
if(TARGET mlsd_eval)
  set(mlsd_official_sap
    "320x320_tiny display 22.8 26.8 28.5"  "320x320_tiny eval 46.8 54.3 57.6"
    "320x320_large display 24.1 27.6 29.0" "320x320_large eval 49.5 56.2 59.0"
    "512x512_tiny display 39.4 43.4 45.6"  "512x512_tiny eval 55.9 61.3 64.5"
    "512x512_large display 41.8 45.9 47.7" "512x512_large eval 59.3 64.7 67.4")
  foreach(row IN LISTS mlsd_official_sap)
    separate_arguments(args UNIX_COMMAND "${row}")
    list(GET args 0 key)
    list(GET args 1 preset)
    add_test(NAME Mlsd_Eval.reproduces_official_sap_${key}_${preset}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eval_check.sh $<TARGET_FILE:mlsd_eval>
                     ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH} ${args})
  endforeach()
  # Params::precision = PRECISION_INT16: sAP10 within 0.5 of FP32 on the same set, both printed.
  foreach(key 320x320_tiny 320x320_large 512x512_tiny 512x512_large)
    add_test(NAME Mlsd_Eval.int16_sap_within_half_a_point_of_fp32_${key}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/precision_check.sh $<TARGET_FILE:mlsd_eval>
                     ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH} ${key})
  endforeach()
endif()

# Smoke tests of the samples: each runs as a user would and checks what it wrote.
add_executable(sample_check tools/sample_check.cpp)
target_link_libraries(sample_check PRIVATE opencv_imgcodecs opencv_imgproc)
if(MLSD_USE_videoio)
  target_link_libraries(sample_check PRIVATE opencv_videoio)
  target_compile_definitions(sample_check PRIVATE MLSD_WITH_VIDEOIO)
endif()
if(TARGET compare_lsd)
  add_test(NAME Mlsd_Samples.compare_lsd_on_shared_images
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/samples_smoke.sh compare $<TARGET_FILE:compare_lsd>
                   $<TARGET_FILE:sample_check> ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH})
endif()
if(TARGET mlsd_video)
  add_test(NAME Mlsd_Samples.mlsd_video_on_a_sequence_of_shared_images
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/samples_smoke.sh video $<TARGET_FILE:mlsd_video>
                   $<TARGET_FILE:sample_check> ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH})
endif()

# The use cases: box mode, document scanning, ControlNet line maps, folders (resume, shards).
foreach(part squares linemap folder)
  if(TARGET mlsd_detect)
    add_test(NAME Mlsd_UseCases.${part}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/use_cases_smoke.sh ${part} $<TARGET_FILE:mlsd_detect>
                     $<TARGET_FILE:sample_check> ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH})
  endif()
endforeach()
if(TARGET mlsd_scan)
  add_test(NAME Mlsd_UseCases.scan
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/use_cases_smoke.sh scan $<TARGET_FILE:mlsd_scan>
                   $<TARGET_FILE:sample_check> ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH})
endif()

# Folder mode as a Slurm job array (samples/slurm/) on a real one-node Slurm that the check starts
# and stops (scripts/slurm_local.sh, as root): requeue mid-run, merge, resubmission.
if(TARGET mlsd_detect)
  add_test(NAME Mlsd_Slurm.array_job_requeue_and_merge
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_check.sh $<TARGET_FILE:mlsd_detect>
                   $<TARGET_FILE:sample_check> ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Mlsd_Slurm.array_job_requeue_and_merge PROPERTIES TIMEOUT 300)
endif()

# The API reference builds with warnings as errors (every public symbol documented).
if(TARGET doc)
  add_test(NAME Mlsd_Doc.api_reference_builds_without_warnings
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target doc)
endif()

# cmake --install into a temporary prefix, then a downstream project with find_package(mlsd).
add_test(NAME Mlsd_Install.downstream_project_builds_and_runs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${MLSD_MODELS_DIR})

# Training side (training/, Debian's python3-torch): its pytest suite, and its ONNX export
# loaded by this module.
find_program(MLSD_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MLSD_SYSTEM_PYTHON)
  add_test(NAME Mlsd_Training.pytest
           COMMAND ${MLSD_SYSTEM_PYTHON} -m pytest -q training/tests
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Mlsd_Training.pytest PROPERTIES
    ENVIRONMENT "MLSD_MODELS_DIR=${MLSD_MODELS_DIR};MLSD_TEST_DATA_PATH=${MLSD_TEST_DATA_PATH}")
  if(TARGET mlsd_detect)
    add_test(NAME Mlsd_Training.exported_model_loads_and_matches_official
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/training_export_check.sh $<TARGET_FILE:mlsd_detect>
                     ${CMAKE_SOURCE_DIR} ${MLSD_MODELS_DIR} ${MLSD_TEST_DATA_PATH})
  endif()
endif()

# The Python package (python/, issue 24): built into a fresh venv against this build's library,
# then its pytest suite, which compares it with the C++ results of lines_reference and mlsd_detect.
add_executable(lines_reference tools/lines_reference.cpp)
target_link_libraries(lines_reference PRIVATE mlsd::mlsd opencv_imgcodecs)
if(MLSD_SYSTEM_PYTHON AND TARGET mlsd_detect)
  set(mlsd_python_venv ${CMAKE_BINARY_DIR}/python-venv)
  add_test(NAME Mlsd_Python.package_installs_into_a_clean_venv
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_check.sh install ${mlsd_python_venv} ${CMAKE_SOURCE_DIR}
                   $<TARGET_FILE:mlsd>)
  add_test(NAME Mlsd_Python.pytest
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_check.sh pytest ${mlsd_python_venv} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Mlsd_Python.package_installs_into_a_clean_venv PROPERTIES FIXTURES_SETUP mlsd_python)
  set_tests_properties(Mlsd_Python.pytest PROPERTIES FIXTURES_REQUIRED mlsd_python TIMEOUT 300
    ENVIRONMENT "MLSD_MODELS_DIR=${MLSD_MODELS_DIR};MLSD_TEST_DATA_PATH=${MLSD_TEST_DATA_PATH};MLSD_DETECT=$<TARGET_FILE:mlsd_detect>;MLSD_LINES_REFERENCE=$<TARGET_FILE:lines_reference>")
endif()

# The shell checks skip (exit 77) when the test data or models are missing, unless
# OPENCV_TEST_REQUIRE_DATA=1 (test/require_data.sh), and carry a label each.
get_property(mlsd_shell_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS mlsd_shell_tests)
  string(REGEX MATCH "^Mlsd_[A-Za-z]+" group "${t}")
  set(label "")
  if(group STREQUAL "Mlsd_Cli" OR group STREQUAL "Mlsd_Samples" OR group STREQUAL "Mlsd_UseCases")
    set(label samples)
  elseif(group STREQUAL "Mlsd_Eval")
    set(label eval)
  elseif(group STREQUAL "Mlsd_Doc")
    set(label doc)
  elseif(group STREQUAL "Mlsd_Install")
    set(label install)
  elseif(group STREQUAL "Mlsd_Training")
    set(label training)
  elseif(group STREQUAL "Mlsd_Slurm")
    set(label slurm)
  elseif(group STREQUAL "Mlsd_Python")
    set(label python)
  endif()
  if(label)
    set_tests_properties(${t} PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77)
  endif()
endforeach()
