cmake_minimum_required(VERSION 3.16)
project(pomdp_rl CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# catkin snapshots the environment of the devel space at configure time (env.sh, which the
# rostests run under); the Python folder of the generated messages must exist by then, or a first
# build's rostests cannot import them.
if(NOT CATKIN_DEVEL_PREFIX)
  set(CATKIN_DEVEL_PREFIX ${CMAKE_BINARY_DIR}/devel)
endif()
file(MAKE_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages)
find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib rosbag std_msgs sensor_msgs nav_msgs tf2_msgs visualization_msgs rosgraph_msgs std_srvs diagnostic_msgs
  message_generation dynamic_reconfigure)
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)  # a URDF robot's import (src/tasks/urdf_model.cpp)
find_package(Eigen3 REQUIRED)
find_package(CLI11 REQUIRED)
# A robot's computer needs no learning stack: ON builds the torch-free layers (base to robot),
# the robot-side nodelets and the tools on them, without looking for libtorch
# (scripts/build --robot-only).
option(POMDP_RL_ROBOT_ONLY "Build only what a robot runs: no libtorch, no learning" OFF)
if(NOT POMDP_RL_ROBOT_ONLY)
  find_package(Torch REQUIRED)
  # The networks' passes call the BLAS that libtorch calls (libblas, whichever the system selects).
  set(BLA_VENDOR Generic)
  find_package(BLAS REQUIRED)
endif()
find_package(ZLIB REQUIRED)  # the training record (record.f32.gz)

add_message_files(FILES Observation.msg Action.msg EpisodeSummary.msg EvaluationSummary.msg)
add_service_files(FILES Reset.srv Describe.srv)
generate_messages(DEPENDENCIES std_msgs)

set(POMDP_RL_ROBOT_LIBRARIES pomdp_rl_base pomdp_rl_tasks pomdp_rl_degradation pomdp_rl_environment pomdp_rl_robot
    pomdp_rl_nodelets)
set(POMDP_RL_LEARNING_LIBRARIES pomdp_rl_learning pomdp_rl_agents pomdp_rl_training pomdp_rl_agent_nodelet)
if(POMDP_RL_ROBOT_ONLY)
  set(POMDP_RL_LEARNING_LIBRARIES)
endif()
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${POMDP_RL_ROBOT_LIBRARIES} ${POMDP_RL_LEARNING_LIBRARIES}
  # what the exported headers (include/pomdp_rl/ros/) include
  CATKIN_DEPENDS message_runtime roscpp nodelet rosbag std_msgs sensor_msgs nav_msgs tf2_msgs visualization_msgs std_srvs diagnostic_msgs
                 rosgraph_msgs dynamic_reconfigure
)

# ---- the layers, one library each, bottom first; a layer links only the layers below it, so an
# include that runs upward does not build (test/check_layers.py checks every include too) ----
function(pomdp_rl_layer name)
  cmake_parse_arguments(LAYER "" "" "SOURCES;LINKS" ${ARGN})
  add_library(pomdp_rl_${name} ${LAYER_SOURCES})
  target_include_directories(pomdp_rl_${name} PUBLIC include)
  target_link_libraries(pomdp_rl_${name} PUBLIC ${LAYER_LINKS})
  set_target_properties(pomdp_rl_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# torch-free: what a robot computer runs
# The build's identity (base/build_info.h), refreshed at every build: each run records it.
set(POMDP_RL_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
set(POMDP_RL_BUILD_INFO_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${POMDP_RL_BUILD_INFO}
    -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake)
execute_process(COMMAND ${POMDP_RL_BUILD_INFO_COMMAND})
add_custom_target(pomdp_rl_build_info COMMAND ${POMDP_RL_BUILD_INFO_COMMAND} BYPRODUCTS ${POMDP_RL_BUILD_INFO}
  COMMENT "Checking the build's commit")
pomdp_rl_layer(base
  SOURCES src/base/random.cpp src/base/state_io.cpp src/base/checked_file.cpp src/base/observation_layout.cpp
          src/base/strict_number.cpp src/base/text.cpp src/base/yaml_file.cpp ${POMDP_RL_BUILD_INFO}
  LINKS yaml-cpp)
add_dependencies(pomdp_rl_base pomdp_rl_build_info)
# Every source of src/tasks/: a new task's file is picked up without an edit here.
file(GLOB task_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tasks/*.cpp)
pomdp_rl_layer(tasks
  SOURCES ${task_sources}
  LINKS pomdp_rl_base mujoco::mujoco tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})  # dladdr: the installed models beside the library
target_compile_definitions(pomdp_rl_tasks PRIVATE POMDP_RL_MODEL_DIR="${PROJECT_SOURCE_DIR}/models"
  POMDP_RL_TASK_DIR="${PROJECT_SOURCE_DIR}/config/tasks")
pomdp_rl_layer(degradation
  SOURCES src/degradation/stages.cpp src/degradation/chain.cpp src/degradation/observers.cpp src/degradation/joint_states.cpp
  LINKS pomdp_rl_base yaml-cpp)
pomdp_rl_layer(environment
  SOURCES src/environment/environment.cpp src/environment/observed_environment.cpp src/environment/reward_accumulator.cpp
  LINKS pomdp_rl_tasks pomdp_rl_degradation)
pomdp_rl_layer(robot
  SOURCES src/robot/eigen_policy.cpp src/robot/ghost.cpp src/robot/joint_state_observer.cpp src/robot/urdf.cpp
  LINKS pomdp_rl_environment Eigen3::Eigen)
# libtorch: learning
if(NOT POMDP_RL_ROBOT_ONLY)
pomdp_rl_layer(learning
  SOURCES src/learning/networks.cpp src/learning/flat_adam.cpp src/learning/lstm_sequence.cpp
          src/learning/replay_buffer.cpp src/learning/named_state.cpp src/learning/policy_input.cpp
          src/learning/parameters.cpp
  LINKS pomdp_rl_base ${TORCH_LIBRARIES} BLAS::BLAS yaml-cpp)
# Adam's and Polyak's element loops: sqrt vectorised (no errno), no fused multiply-adds, so that
# every CPU rounds them alike (the files say why).
set_source_files_properties(src/learning/flat_adam.cpp src/learning/parameters.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
# Every source of src/agents/, as of src/tasks/: a new algorithm's file needs no edit here.
file(GLOB agent_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/agents/*.cpp)
pomdp_rl_layer(agents
  SOURCES ${agent_sources}
  LINKS pomdp_rl_learning)
pomdp_rl_layer(training
  SOURCES src/training/train_config.cpp src/training/trainer.cpp src/training/training_record.cpp
          src/training/run_folder.cpp src/training/trained_run.cpp src/training/policy_export.cpp src/training/describe.cpp
          src/training/process.cpp src/training/provenance.cpp src/training/crc32.cpp
  LINKS pomdp_rl_agents pomdp_rl_robot ZLIB::ZLIB)
# libtorch's headers cost a dozen seconds of every file that includes them, more than most of
# these files' own code: each learning layer compiles as one file (a unity build), which makes its
# files keep their file-local names apart.
set_target_properties(pomdp_rl_learning pomdp_rl_agents pomdp_rl_training PROPERTIES UNITY_BUILD ON
  UNITY_BUILD_BATCH_SIZE 0)
endif()

# ---- the ROS graph: thin adapters around the layers, as nodelets (and one process each). The
# robot side (simulator, stages, logger, JointState adapter, policy, ghost) does not link
# libtorch; only the agent nodelet does ----
add_library(pomdp_rl_nodelets SHARED
  src/ros/messages.cpp
  src/ros/graph_exit.cpp
  src/ros/served_queue.cpp
  src/ros/single_publisher.cpp
  src/ros/topic_setup.cpp
  src/ros/simulator.cpp
  src/ros/sim_nodelet.cpp
  src/ros/degradation_nodelet.cpp
  src/ros/stage_reconfigure.cpp
  src/ros/bag_logger_nodelet.cpp
  src/ros/joint_state_input.cpp
  src/ros/joint_state_adapter_nodelet.cpp
  src/ros/policy_nodelet.cpp
  src/ros/markers.cpp
  src/ros/robot_state_publishing.cpp
  src/ros/ghost_nodelet.cpp
)
target_include_directories(pomdp_rl_nodelets PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(pomdp_rl_nodelets PUBLIC pomdp_rl_robot ${catkin_LIBRARIES})
add_dependencies(pomdp_rl_nodelets ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(pomdp_rl_nodelets PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib)
set(POMDP_RL_NODES sim_node:pomdp_rl/Sim bag_logger:pomdp_rl/BagLogger policy_node:pomdp_rl/Policy
    joint_state_adapter:pomdp_rl/JointStateAdapter ghost_node:pomdp_rl/Ghost)
if(NOT POMDP_RL_ROBOT_ONLY)
  add_library(pomdp_rl_agent_nodelet SHARED src/ros/agent_nodelet.cpp src/ros/ros_environment.cpp)
  target_link_libraries(pomdp_rl_agent_nodelet PUBLIC pomdp_rl_nodelets pomdp_rl_training)
  add_dependencies(pomdp_rl_agent_nodelet ${PROJECT_NAME}_generate_messages_cpp)
  set_target_properties(pomdp_rl_agent_nodelet PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib)
  list(APPEND POMDP_RL_NODES agent_node:pomdp_rl/Agent)
endif()

foreach(node ${POMDP_RL_NODES})
  string(REPLACE ":" ";" parts ${node})
  list(GET parts 0 name)
  list(GET parts 1 type)
  add_executable(${name} src/ros/standalone_main.cpp)
  target_compile_definitions(${name} PRIVATE POMDP_RL_NODE_NAME="${name}" POMDP_RL_NODELET="${type}")
  target_link_libraries(${name} pomdp_rl_nodelets)
  list(APPEND POMDP_RL_ROS_EXECUTABLES ${name})
  if(NOT name STREQUAL "agent_node")
    list(APPEND POMDP_RL_ROBOT_EXECUTABLES ${name})  # what test_robot_side_needs_no_libtorch reads
  endif()
endforeach()
add_executable(manager src/ros/manager_main.cpp)
target_link_libraries(manager pomdp_rl_nodelets)
add_executable(degradation_chain src/ros/degradation_chain_main.cpp)
target_link_libraries(degradation_chain pomdp_rl_nodelets)
list(APPEND POMDP_RL_ROS_EXECUTABLES manager degradation_chain)
list(APPEND POMDP_RL_ROBOT_EXECUTABLES manager degradation_chain)
set_target_properties(${POMDP_RL_ROS_EXECUTABLES} PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- command-line tools (rosrun pomdp_rl <tool>) ----
add_executable(rollout src/tools/rollout.cpp)
target_link_libraries(rollout pomdp_rl_environment CLI11::CLI11)
set_target_properties(rollout PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
set(POMDP_RL_ROBOT_TOOLS rollout urdf bench_task_step bench_policy)
set(POMDP_RL_TOOLS ${POMDP_RL_ROBOT_TOOLS})
add_executable(urdf src/tools/urdf.cpp)
target_link_libraries(urdf pomdp_rl_robot CLI11::CLI11)
set_target_properties(urdf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
add_executable(bench_task_step bench/task_step.cpp)
target_link_libraries(bench_task_step pomdp_rl_environment CLI11::CLI11)
set_target_properties(bench_task_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
add_executable(bench_policy bench/policy.cpp)
target_link_libraries(bench_policy pomdp_rl_robot CLI11::CLI11)
set_target_properties(bench_policy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
# the tools and benchmarks of the learning layers
if(NOT POMDP_RL_ROBOT_ONLY)
list(APPEND POMDP_RL_TOOLS play train export_tool bench_update_speed bench_checkpoint)
add_executable(play src/tools/play.cpp)
target_link_libraries(play pomdp_rl_training CLI11::CLI11)
set_target_properties(play PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
# `export` is a CMake command: the target has another name, the program this one.
add_executable(export_tool src/tools/export.cpp)
target_link_libraries(export_tool pomdp_rl_training CLI11::CLI11)
set_target_properties(export_tool PROPERTIES OUTPUT_NAME export RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
add_executable(train src/tools/train.cpp)
target_link_libraries(train pomdp_rl_training CLI11::CLI11)
set_target_properties(train PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(bench_update_speed bench/update_speed.cpp)
target_link_libraries(bench_update_speed pomdp_rl_training CLI11::CLI11)
target_compile_definitions(bench_update_speed PRIVATE POMDP_RL_BENCH_DIR="${PROJECT_SOURCE_DIR}/bench")
set_target_properties(bench_update_speed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(bench_checkpoint bench/checkpoint.cpp)
target_link_libraries(bench_checkpoint pomdp_rl_training CLI11::CLI11)
set_target_properties(bench_checkpoint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(TARGETS ${POMDP_RL_ROBOT_LIBRARIES} ${POMDP_RL_LEARNING_LIBRARIES} ${POMDP_RL_TOOLS}
  ${POMDP_RL_ROS_EXECUTABLES}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY models config launch data robots DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The user's scripts and their Python package, laid out in the share folder as in the source tree
# (rosrun finds them there, and they find launch/, data/ and the programs from where they are);
# the source tree's own workflow (setup, build, test, demo, bench) stays out.
install(DIRECTORY scripts/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts USE_SOURCE_PERMISSIONS
  PATTERN __pycache__ EXCLUDE
  PATTERN setup EXCLUDE PATTERN build EXCLUDE PATTERN test EXCLUDE PATTERN demo EXCLUDE PATTERN bench EXCLUDE)

# ---- tests (registered with CTest; run `ctest` in the build folder) ----
if(CATKIN_ENABLE_TESTING)
  enable_testing()
  set(POMDP_RL_TEST_DATA ${PROJECT_SOURCE_DIR}/test/data)
  foreach(name test_models test_tasks test_degradation test_observers test_reward_accumulator test_environment
               test_joint_states test_ghost test_urdf test_task_files)
    catkin_add_gtest(${name} test/${name}.cpp)
    target_link_libraries(${name} pomdp_rl_robot gtest_main)
    target_compile_definitions(${name} PRIVATE POMDP_RL_TEST_DATA="${POMDP_RL_TEST_DATA}"
      POMDP_RL_MODEL_DIR="${PROJECT_SOURCE_DIR}/models" POMDP_RL_TASK_DIR="${PROJECT_SOURCE_DIR}/config/tasks")
  endforeach()
  # the simulator node's rules, without a roscore
  catkin_add_gtest(test_simulator test/test_simulator.cpp)
  target_link_libraries(test_simulator pomdp_rl_nodelets gtest_main)
  # every include against the layer order, and the check's own proof that it can fail
  add_test(NAME test_layers COMMAND python3 ${PROJECT_SOURCE_DIR}/test/check_layers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME test_layers_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/test/check_layers.py --self-test)
  # the robot side needs no libtorch: no NEEDED entry of its libraries and nodes names it
  set(POMDP_RL_ROBOT_FILES)
  foreach(target ${POMDP_RL_ROBOT_LIBRARIES} ${POMDP_RL_ROBOT_EXECUTABLES} ${POMDP_RL_ROBOT_TOOLS})
    list(APPEND POMDP_RL_ROBOT_FILES $<TARGET_FILE:${target}>)
  endforeach()
  add_test(NAME test_robot_side_needs_no_libtorch
    COMMAND ${PROJECT_SOURCE_DIR}/test/robot_side_test.sh needed ${POMDP_RL_ROBOT_FILES})
  if(NOT POMDP_RL_ROBOT_ONLY)
  # the robot-only build (scripts/build --robot-only) from this source tree, CMake told not to find
  # libtorch, and its own tests
  add_test(NAME test_robot_only_build COMMAND ${PROJECT_SOURCE_DIR}/test/robot_side_test.sh build ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_robot_only_build PROPERTIES TIMEOUT 1500)
  # the learning layers' unit tests, one program compiled as one file (libtorch's headers once)
  catkin_add_gtest(test_learning_layers test/test_replay.cpp test/test_agents.cpp test/test_train_config.cpp
    test/test_eigen_policy.cpp test/test_training_record.cpp)
  target_link_libraries(test_learning_layers pomdp_rl_training gtest_main)
  set_target_properties(test_learning_layers PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  # The learning checks and the exact resumes, minutes in all, as gtest shards (each runs every
  # fourth case), so that `ctest -j` runs them side by side.
  foreach(name test_learning test_resume)
    catkin_add_executable_with_gtest(${name} test/${name}.cpp)
    target_link_libraries(${name} pomdp_rl_training gtest_main)
    foreach(shard 0 1 2 3)
      add_test(NAME ${name}_${shard} COMMAND ${name})
      set_tests_properties(${name}_${shard} PROPERTIES ENVIRONMENT "GTEST_TOTAL_SHARDS=4;GTEST_SHARD_INDEX=${shard}")
    endforeach()
  endforeach()
  # the paper-width LSTM-TD3 learning case, minutes long: `scripts/test -L long` (the test command skips it)
  add_test(NAME test_learning_long COMMAND test_learning --gtest_filter=Long*)
  set_tests_properties(test_learning_long PROPERTIES LABELS long ENVIRONMENT POMDP_RL_LONG_TESTS=1)
  add_test(NAME test_train_cli
    COMMAND ${PROJECT_SOURCE_DIR}/test/train_cli_test.sh $<TARGET_FILE:train> ${POMDP_RL_TEST_DATA})
  # checkpoints against their manifests, and a full disk at every file a run writes (an LD_PRELOAD shim)
  add_library(full_disk MODULE test/fault/full_disk.cpp)
  target_link_libraries(full_disk ${CMAKE_DL_LIBS})
  foreach(algo td3 ppo)
    add_test(NAME test_checkpoint_integrity_${algo}
      COMMAND ${PROJECT_SOURCE_DIR}/test/checkpoint_integrity_test.sh $<TARGET_FILE:train> $<TARGET_FILE:full_disk> ${algo})
  endforeach()
  # a robot of one's own (task files, MJCF and URDF) through the tools, and bad task files
  add_test(NAME test_task_file_cli
    COMMAND ${PROJECT_SOURCE_DIR}/test/task_file_cli_test.sh $<TARGET_FILE:train> $<TARGET_FILE:play>
      $<TARGET_FILE:rollout> $<TARGET_FILE:urdf> ${PROJECT_SOURCE_DIR})
  # a run folder sealed against the edits, copies, deletions and bad numbers a user can throw at it
  add_test(NAME test_sealed_run
    COMMAND ${PROJECT_SOURCE_DIR}/test/sealed_run_test.sh $<TARGET_FILE:train> $<TARGET_FILE:play> ${PROJECT_SOURCE_DIR})
  # values that would make a run non-finite or hang: refused before anything is written
  add_test(NAME test_bad_values
    COMMAND ${PROJECT_SOURCE_DIR}/test/bad_values_test.sh $<TARGET_FILE:train> $<TARGET_FILE:rollout> ${PROJECT_SOURCE_DIR})
  add_test(NAME test_rollout_cli
    COMMAND ${PROJECT_SOURCE_DIR}/test/rollout_cli_test.sh $<TARGET_FILE:rollout> ${POMDP_RL_TEST_DATA})
  # the ROS graph on a real roscore (rostest)
  find_package(rostest REQUIRED)
  foreach(name nodelets stages sim graph graph_hardening joint_states joint_state_adapter policy fail_safe ghost replay drive urdf)
    add_rostest(test/ros/${name}.test DEPENDENCIES pomdp_rl_nodelets pomdp_rl_agent_nodelet manager sim_node agent_node degradation_chain train
                policy_node joint_state_adapter ghost_node export_tool play urdf)
  endforeach()
  # the wrappers and launch files as a user runs them, from a folder of their own, on a roscore of the test's own
  add_test(NAME test_ros_day_one COMMAND ${PROJECT_SOURCE_DIR}/test/ros/day_one_test.sh ${CATKIN_DEVEL_PREFIX}/setup.bash)
  set_tests_properties(test_ros_day_one PROPERTIES TIMEOUT 900)
  # a refused experiment (a re-run on a finished run, a train folder, a bag there) touches nothing
  add_test(NAME test_ros_rerun COMMAND ${PROJECT_SOURCE_DIR}/test/ros/rerun_test.sh ${CATKIN_DEVEL_PREFIX}/setup.bash)
  set_tests_properties(test_ros_rerun PROPERTIES TIMEOUT 600)
  # every reader of a run folder (resume, play, export, the agent's play mode) refuses a tampered one
  add_test(NAME test_sealed_readers
    COMMAND ${PROJECT_SOURCE_DIR}/test/ros/sealed_readers_test.sh ${CATKIN_DEVEL_PREFIX}/setup.bash ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_sealed_readers PROPERTIES TIMEOUT 600)
  # a robot of one's own (a task file over its own model) through the graph, the bag read back
  add_test(NAME test_ros_own_robot
    COMMAND ${PROJECT_SOURCE_DIR}/test/ros/own_robot_test.sh ${CATKIN_DEVEL_PREFIX}/setup.bash ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_ros_own_robot PROPERTIES TIMEOUT 600)
  # the install space (catkin_make install), moved, run from its setup.bash alone
  add_test(NAME test_install_space COMMAND ${PROJECT_SOURCE_DIR}/test/ros/install_space_test.sh ${CMAKE_BINARY_DIR})
  add_rostest_gtest(topic_setup_test test/ros/topic_setup.test test/ros/topic_setup_test.cpp)
  target_link_libraries(topic_setup_test pomdp_rl_nodelets)
  # sweeps, reports and the diagnostic (Python)
  include(test/experiments/tests.cmake)
  # The longest tests first (their seconds on 2 cores): ctest -j starts the costliest first, and a
  # fresh build has no timings of its own yet.
  set_tests_properties(test_robot_only_build PROPERTIES COST 190)
  set_tests_properties(_ctest_pomdp_rl_rostest_test_ros_graph_hardening.test PROPERTIES COST 130)
  set_tests_properties(_ctest_pomdp_rl_rostest_test_ros_graph.test PROPERTIES COST 60)
  set_tests_properties(test_checkpoint_integrity_td3 test_checkpoint_integrity_ppo PROPERTIES COST 150)
  set_tests_properties(test_ros_day_one PROPERTIES COST 120)
  set_tests_properties(test_sealed_run test_task_file_cli PROPERTIES COST 50)
  set_tests_properties(test_learning_0 test_learning_1 test_learning_2 test_learning_3 test_train_cli PROPERTIES COST 90)
  endif()
endif()
