# The checks that are not GoogleTests: the tools and samples run as a user runs them, the
# official sAP figures, the docs, install + find_package, the training side, Slurm and the Python
# package. Each is a CTest entry run through checks/run.sh, with its label; they skip (exit 77)
# when the test data or models are missing, unless OPENCV_TEST_REQUIRE_DATA=1.

# mlsd_add_check(NAME LABEL SCRIPT ARGS...): CTest entry NAME running checks/SCRIPT.sh ARGS.
function(mlsd_add_check name label script)
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77)
endfunction()

set(models ${MLSD_MODELS_DIR})
set(data ${MLSD_TEST_DATA_PATH})

# What the shell checks cannot do themselves: image sizes and decoding (sample_check), the C++
# lines the Python package is compared with (lines_reference).
add_executable(sample_check tools/sample_check.cpp)
target_link_libraries(sample_check PRIVATE opencv_imgcodecs opencv_imgproc)
if(MLSD_USE_videoio)
  target_link_libraries(sample_check PRIVATE opencv_videoio)
  target_compile_definitions(sample_check PRIVATE MLSD_WITH_VIDEOIO)
endif()
add_executable(lines_reference tools/lines_reference.cpp)
target_link_libraries(lines_reference PRIVATE mlsd::mlsd opencv_imgcodecs)
set(image_check $<TARGET_FILE:sample_check>)

if(TARGET mlsd_detect)
  mlsd_add_check(Mlsd_Cli.detect_building samples cli_smoke $<TARGET_FILE:mlsd_detect> ${models} ${data})
  # The use cases: squares mode, ControlNet line maps, folders (resume, shards, reduced decode).
  foreach(part squares linemap folder)
    mlsd_add_check(Mlsd_UseCases.${part} samples use_cases_smoke ${part} $<TARGET_FILE:mlsd_detect> ${image_check} ${models} ${data})
  endforeach()
  # Images with no segment (and noise) through every tool and sample, folder mode with drawing included.
  mlsd_add_check(Mlsd_UseCases.images_without_segments_through_every_tool samples no_segment_smoke ${CMAKE_BINARY_DIR}
                 ${image_check} ${models})
  # Folder mode as a Slurm job array (samples/slurm/) on a real one-node Slurm that the check starts
  # and stops (scripts/slurm_local.sh, as root): requeue mid-run, merge, resubmission.
  mlsd_add_check(Mlsd_Slurm.array_job_requeue_and_merge slurm slurm_array_check $<TARGET_FILE:mlsd_detect> ${image_check}
                 ${models} ${data} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Mlsd_Slurm.array_job_requeue_and_merge PROPERTIES TIMEOUT 300)
endif()
if(TARGET mlsd_scan)
  mlsd_add_check(Mlsd_UseCases.scan samples use_cases_smoke scan $<TARGET_FILE:mlsd_scan> ${image_check} ${models} ${data})
endif()
if(TARGET compare_lsd)
  mlsd_add_check(Mlsd_Samples.compare_lsd_on_shared_images samples samples_smoke compare $<TARGET_FILE:compare_lsd>
                 ${image_check} ${models} ${data})
endif()
if(TARGET lsd_side_by_side)
  mlsd_add_check(Mlsd_Samples.lsd_side_by_side_on_building samples samples_smoke side_by_side
                 $<TARGET_FILE:lsd_side_by_side> ${image_check} ${models} ${data})
endif()
if(TARGET mlsd_video)
  mlsd_add_check(Mlsd_Samples.mlsd_video_on_a_sequence_of_shared_images samples samples_smoke video
                 $<TARGET_FILE:mlsd_video> ${image_check} ${models} ${data})
endif()
if(TARGET line_matching)
  mlsd_add_check(Mlsd_Samples.line_matching_finds_correct_lbd_matches_across_a_homography samples line_matching_check
                 $<TARGET_FILE:line_matching> ${image_check} ${models} ${data})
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
    mlsd_add_check(Mlsd_Eval.reproduces_official_sap_${key}_${preset} eval eval_check $<TARGET_FILE:mlsd_eval>
                   ${models} ${data} ${args})
  endforeach()
  # mlsd_eval --repeatability: its line and ranges on 3 images, exact figures under --identity.
  mlsd_add_check(Mlsd_Eval.repeatability_line_and_identity eval repeatability_check $<TARGET_FILE:mlsd_eval>
                 ${models} ${data})
  # Params::precision = PRECISION_INT16, PRECISION_BF16 and PRECISION_INT8: sAP10 within 0.5 of
  # FP32 on the same set, both printed (skipped where the CPU lacks the precision).
  foreach(precision int16 bf16 int8)
    foreach(key 320x320_tiny 320x320_large 512x512_tiny 512x512_large)
      mlsd_add_check(Mlsd_Eval.${precision}_sap_within_half_a_point_of_fp32_${key} eval precision_check $<TARGET_FILE:mlsd_eval>
                     ${models} ${data} ${key} ${precision})
    endforeach()
  endforeach()
endif()

# The API reference builds with warnings as errors (every public symbol documented).
if(TARGET doc)
  add_test(NAME Mlsd_Doc.api_reference_builds_without_warnings
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target doc)
  set_tests_properties(Mlsd_Doc.api_reference_builds_without_warnings PROPERTIES LABELS doc SKIP_RETURN_CODE 77)
endif()
# The commands README.md and doc/tutorial.md give name programs this build has, with flags those
# programs take.
mlsd_add_check(Mlsd_Doc.commands_name_programs_and_flags_that_exist doc doc_commands ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})

# cmake --install into a temporary prefix, then a downstream project with find_package(mlsd).
mlsd_add_check(Mlsd_Install.downstream_project_builds_and_runs install install_check ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${models})

# Training side (training/, Debian's python3-torch): its pytest suite, and its ONNX export
# loaded by this module.
find_program(MLSD_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MLSD_SYSTEM_PYTHON)
  add_test(NAME Mlsd_Training.pytest
           COMMAND ${MLSD_SYSTEM_PYTHON} -m pytest -q training/tests
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # Alone (RUN_SERIAL), on torch's two threads: beside the other tests of ctest -j2 they
  # oversubscribe the cores (19 min), on one thread beside them it is the whole run's length (16).
  set_tests_properties(Mlsd_Training.pytest PROPERTIES LABELS training SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
    ENVIRONMENT "MLSD_MODELS_DIR=${models};MLSD_TEST_DATA_PATH=${data}")
  if(TARGET mlsd_detect)
    mlsd_add_check(Mlsd_Training.exported_model_loads_and_matches_official training training_export_check
                   $<TARGET_FILE:mlsd_detect> ${CMAKE_SOURCE_DIR} ${models} ${data})
  endif()
endif()

# The Python package (python/): built into a fresh venv against this build's library, then its
# pytest suite, which compares it with the C++ results of lines_reference and mlsd_detect.
if(MLSD_SYSTEM_PYTHON AND TARGET mlsd_detect)
  set(venv ${CMAKE_BINARY_DIR}/python-venv)
  mlsd_add_check(Mlsd_Python.package_installs_into_a_clean_venv python python_check install ${venv} ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:mlsd>)
  mlsd_add_check(Mlsd_Python.pytest python python_check pytest ${venv} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Mlsd_Python.package_installs_into_a_clean_venv PROPERTIES FIXTURES_SETUP mlsd_python)
  set_tests_properties(Mlsd_Python.pytest PROPERTIES FIXTURES_REQUIRED mlsd_python TIMEOUT 300
    ENVIRONMENT "MLSD_MODELS_DIR=${models};MLSD_TEST_DATA_PATH=${data};MLSD_DETECT=$<TARGET_FILE:mlsd_detect>;MLSD_LINES_REFERENCE=$<TARGET_FILE:lines_reference>")
endif()
