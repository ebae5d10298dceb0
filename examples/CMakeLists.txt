# Runnable programs. Command lines are parsed with CLI11 (Debian's libcli11-dev).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

# hoil_example(NAME SOURCE): an example program named NAME.
function(hoil_example name source)
  hoil_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE CLI11::CLI11)
endfunction()

hoil_example(hoil-density-ratio-demo density_ratio_demo.cpp)

# Data-parallel training under an MPI launcher where MPI was found (examples/process_group.hpp).
function(hoil_example_with_mpi name)
  if(TARGET hoil::mpi)
    target_link_libraries(${name} PRIVATE hoil::mpi)
  endif()
endfunction()
hoil_example(hoil-expert expert.cpp)
target_link_libraries(hoil-expert PRIVATE nlohmann_json::nlohmann_json)
hoil_example_with_mpi(hoil-expert)
hoil_example(hoil-collect collect.cpp)
hoil_example(hoil-dagger dagger.cpp)
target_link_libraries(hoil-dagger PRIVATE nlohmann_json::nlohmann_json)
hoil_example(hoil-gail gail.cpp)
target_link_libraries(hoil-gail PRIVATE nlohmann_json::nlohmann_json)
hoil_example_with_mpi(hoil-gail)

if(HOIL_BUILD_TESTS)
  # The demo passes only if the trained discriminator comes within 2 points of the Bayes accuracy.
  add_test(NAME example_density_ratio_demo
           COMMAND hoil-density-ratio-demo --steps 800 --out ${CMAKE_CURRENT_BINARY_DIR}/example_density_ratio_demo)
endif()

if(HOIL_BUILD_TESTS)
  # An expert trained briefly, then rolled out into a dataset: the two programs work together.
  set(expert_dir ${CMAKE_CURRENT_BINARY_DIR}/example_expert_reacher)
  add_test(NAME example_expert_reacher
           COMMAND hoil-expert --task Reacher --steps 4096 --eval-every 4096 --eval-episodes 2 --out ${expert_dir})
  set_tests_properties(example_expert_reacher PROPERTIES FIXTURES_SETUP reacher_expert)
  add_test(NAME example_collect_reacher
           COMMAND hoil-collect --task Reacher --policy ${expert_dir}/policy --episodes 3 --out ${expert_dir}/demos.h5)
  set_tests_properties(example_collect_reacher PROPERTIES FIXTURES_REQUIRED reacher_expert
                       PASS_REGULAR_EXPRESSION "wrote .*demos.h5: 3 episodes of Reacher")
  set_tests_properties(example_collect_reacher PROPERTIES FIXTURES_SETUP reacher_demos)
  add_test(NAME example_gail_reacher
           COMMAND hoil-gail --task Reacher --demos ${expert_dir}/demos.h5 --episodes 3 --view expert --steps 4096 --eval-every 4096
                   --eval-episodes 2 --out ${expert_dir}/gail)
  set_tests_properties(example_gail_reacher PROPERTIES FIXTURES_REQUIRED reacher_demos
                       PASS_REGULAR_EXPRESSION "done: final eval return")
  # A resumed loop counts the earlier processes' whole time, setup included.
  hoil_executable(hoil_test_training_loop training_loop_test.cpp)
  target_include_directories(hoil_test_training_loop PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME example_training_loop_whole_run
           COMMAND hoil_test_training_loop ${CMAKE_CURRENT_BINARY_DIR}/example_training_loop)
  # Killed with SIGKILL and resumed, a run ends with the files of one never interrupted.
  hoil_executable(hoil_test_resume resume_test.cpp)
  target_include_directories(hoil_test_resume PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME example_expert_resume
           COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_expert_resume $<TARGET_FILE:hoil-expert>
                   --task Hopper --steps 40000 --eval-every 8192 --eval-episodes 2 --checkpoint-every 4096)
  add_test(NAME example_gail_resume
           COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_gail_resume $<TARGET_FILE:hoil-gail>
                   --task Reacher --demos ${expert_dir}/demos.h5 --episodes 3 --view expert --steps 24576
                   --eval-every 8192 --eval-episodes 2 --checkpoint-every 2048)
  set_tests_properties(example_gail_resume PROPERTIES FIXTURES_REQUIRED reacher_demos)
  add_test(NAME example_unknown_task COMMAND hoil-expert --task Cheetah --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_unknown_task PROPERTIES PASS_REGULAR_EXPRESSION "unknown MuJoCo task 'Cheetah'")
endif()

# hoil-atari: the pixel -> RAM setting on the built-in arcade games, and on Atari ROMs (--rom)
# where ALE was found (cmake/hoilTargets.cmake).
hoil_example(hoil-atari atari/main.cpp)
target_link_libraries(hoil-atari PRIVATE nlohmann_json::nlohmann_json)
hoil_example_with_mpi(hoil-atari)
if(TARGET hoil_ale)
  target_link_libraries(hoil-atari PRIVATE hoil_ale)
  target_compile_definitions(hoil-atari PRIVATE HOIL_ATARI_WITH_ALE=1)
endif()
if(HOIL_BUILD_TESTS)
  set(atari_dir ${CMAKE_CURRENT_BINARY_DIR}/example_atari)
  add_test(NAME example_atari_list_games COMMAND hoil-atari --list-games)
  set_tests_properties(example_atari_list_games PROPERTIES PASS_REGULAR_EXPRESSION "^bricks\ndodge\nclimb\n$")
  add_test(NAME example_atari_expert COMMAND hoil-atari --game dodge --algo expert --eval-episodes 2 --out ${atari_dir}/expert)
  set_tests_properties(example_atari_expert PROPERTIES PASS_REGULAR_EXPRESSION "dodge: expert .* random .* over 2 games")
  add_test(NAME example_atari_ppo
           COMMAND hoil-atari --game bricks --algo ppo --steps 8192 --eval-every 8192 --eval-episodes 1 --out ${atari_dir}/ppo)
  set_tests_properties(example_atari_ppo PROPERTIES PASS_REGULAR_EXPRESSION "done: ppo on bricks, final eval score")
  add_test(NAME example_atari_ppo_resume
           COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_atari_ppo_resume $<TARGET_FILE:hoil-atari>
                   --game bricks --algo ppo --steps 40960 --eval-every 8192 --eval-episodes 1 --checkpoint-every 2048)
  add_test(NAME example_atari_unknown_game COMMAND hoil-atari --game pong --algo ppo --out ${atari_dir}/unused)
  set_tests_properties(example_atari_unknown_game PROPERTIES PASS_REGULAR_EXPRESSION "unknown built-in game 'pong'; the games are bricks, dodge, climb")
  add_test(NAME example_atari_gama_not_offered COMMAND hoil-atari --game climb --algo gama --out ${atari_dir}/unused)
  set_tests_properties(example_atari_gama_not_offered PROPERTIES PASS_REGULAR_EXPRESSION
                       "--algo gama is not available on the arcade games; .*GAMA is omitted on Atari, as in the paper")
  # The HOIL process, briefly: data, D1/g1 on the screens, pi_2 on the RAM.
  add_test(NAME example_atari_iwre
           COMMAND hoil-atari --game dodge --algo iwre --steps 4096 --episodes 2 --pretrain-epochs 1 --eval-every 4096
                   --eval-episodes 1 --out ${atari_dir}/iwre)
  set_tests_properties(example_atari_iwre PROPERTIES PASS_REGULAR_EXPRESSION "done: iwre on dodge, final eval score"
                       FIXTURES_SETUP atari_iwre)
  # Its summary counts the data's steps, as the progress line does, not their lives, names the
  # game's revision (dodge's 2: its objects' slots ordered) and has D1's preferred actions, and
  # D2's and D1's on every sample of the last rollout, beside the scripted expert's there.
  add_test(NAME example_atari_iwre_summary
           COMMAND /usr/bin/python3 -c "import json, sys; s = json.load(open(sys.argv[1])); print('game', s['game'], 'revision', s['game_revision'], 'demonstrations', s['demonstrations'], 'initial_data', s['initial_data']); sys.exit(0 if s['demonstrations']['steps'] > 10 * s['demonstrations']['episodes'] and s['initial_data']['steps'] > s['initial_data']['episodes'] and s['game'] == 'dodge' and s['game_revision'] == 2 and s['d1_preferred_actions']['instances'] == min(2048, s['demonstrations']['steps']) and abs(sum(s['d1_preferred_actions']['preferred_share']) - 1) < 1e-9 and len(s['d1_preferred_actions']['expert_share']) == 3 and s['final_rollout_preferred_actions']['instances'] == s['copies'] * s['settings']['ppo']['rollout_steps'] and abs(sum(s['final_rollout_preferred_actions']['pi2_share']) - 1) < 1e-9 and 0 <= s['final_rollout_preferred_actions']['d2_agreement_with_d1'] <= 1 and abs(sum(s['final_rollout_preferred_actions']['expert']['share']) - 1) < 1e-9 and max(s['final_rollout_preferred_actions']['expert']['share']) == s['final_rollout_preferred_actions']['expert']['most_frequent_action'] and len(s['final_rollout_preferred_actions']['expert']['share']) == 3 and all(0 <= s['final_rollout_preferred_actions']['expert'][k] <= 1 for k in ('d2_agreement', 'pi2_agreement')) else 1)"
                   ${atari_dir}/iwre/summary.json)
  set_tests_properties(example_atari_iwre_summary PROPERTIES FIXTURES_REQUIRED atari_iwre)
  # The learners' switches, as hoil-mujoco takes them, reach the learner's settings, as the
  # summary records them: two brief runs with the two on/off switches set apart, so that a swap
  # shows (what each switch does is tested in tests/process).
  set(atari_brief --game dodge --algo iwre --steps 4096 --episodes 2 --pretrain-epochs 1 --eval-every 4096 --eval-episodes 1)
  add_test(NAME example_atari_iwre_switches
           COMMAND hoil-atari ${atari_brief} --query-fill-budget 1 --adopt-latent 0 --weight-bound 5 --discriminator-every 3
                   --discriminator-decay 0 --d2-pretraining-epochs 2 --learning-rate 0.001 --out ${atari_dir}/iwre_switches)
  add_test(NAME example_atari_iwre_adopt_latent COMMAND hoil-atari ${atari_brief} --adopt-latent 1 --out ${atari_dir}/iwre_adopt)
  set_tests_properties(example_atari_iwre_switches example_atari_iwre_adopt_latent PROPERTIES
                       PASS_REGULAR_EXPRESSION "done: iwre on dodge, final eval score" FIXTURES_SETUP atari_iwre_switches)
  add_test(NAME example_atari_iwre_switches_summary
           COMMAND /usr/bin/python3 -c "import json, sys; a = json.load(open(sys.argv[1]))['settings']; b = json.load(open(sys.argv[2]))['settings']; k = ('query_fill_budget', 'adopt_latent_demonstrations', 'weight_bound'); print('switches', {x: a[x] for x in k}, a['discriminator'], 'adopt', {x: b[x] for x in k}, b['discriminator']); sys.exit(0 if a['query_fill_budget'] and not a['adopt_latent_demonstrations'] and a['weight_bound'] == 5 and a['discriminator']['discriminator_every'] == 3 and not a['discriminator']['decay_learning_rate'] and a['d2_pretraining_epochs'] == 2 and a['ppo']['learning_rate'] == 0.001 and b['ppo']['learning_rate'] == 0.00025 and b['adopt_latent_demonstrations'] and not b['query_fill_budget'] and b['weight_bound'] == 20 and b['discriminator']['discriminator_every'] == 9 and b['discriminator']['decay_learning_rate'] and b['d2_pretraining_epochs'] == 0 else 1)"
                   ${atari_dir}/iwre_switches/summary.json ${atari_dir}/iwre_adopt/summary.json)
  set_tests_properties(example_atari_iwre_switches_summary PROPERTIES FIXTURES_REQUIRED atari_iwre_switches)
  add_test(NAME example_atari_bad_weight_bound COMMAND hoil-atari --game climb --algo iwre --weight-bound nan --out ${atari_dir}/unused)
  set_tests_properties(example_atari_bad_weight_bound PROPERTIES PASS_REGULAR_EXPRESSION "--weight-bound: expects a finite number, got 'nan'"
                       FAIL_REGULAR_EXPRESSION "\\[1/3\\]")
  add_test(NAME example_atari_bad_learning_rate COMMAND hoil-atari --game dodge --algo ppo --learning-rate 0 --out ${atari_dir}/unused)
  set_tests_properties(example_atari_bad_learning_rate PROPERTIES PASS_REGULAR_EXPRESSION "--learning-rate: expects a number above 0, got '0'")
  add_test(NAME example_atari_bad_switch COMMAND hoil-atari --game climb --algo iwre --query-fill-budget 2 --out ${atari_dir}/unused)
  set_tests_properties(example_atari_bad_switch PROPERTIES PASS_REGULAR_EXPRESSION "--query-fill-budget: expects 0 \\(off\\) or 1 \\(on\\), got '2'")
  # Killed and resumed, a HOIL run on a game ends as one never interrupted: IWRE; LBC, which clones
  # the same teacher again from --data-seed; TPIL, with its encoder's CNN and query buffer in the
  # checkpoint.
  set(atari_resume_brief --game dodge --steps 8192 --episodes 2 --eval-every 4096 --eval-episodes 1 --checkpoint-every 1024)
  foreach(algo_and_options "iwre --pretrain-epochs 1" "lbc --teacher-steps 300" "tpil --pretrain-epochs 1")
    separate_arguments(algo_and_options)
    list(GET algo_and_options 0 algo)
    add_test(NAME example_atari_${algo}_resume
             COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_atari_${algo}_resume $<TARGET_FILE:hoil-atari>
                     ${atari_resume_brief} --algo ${algo_and_options})
  endforeach()
  # TPIL's encoder takes the screens through the Nature CNN's convolutions; it queries O_E.
  add_test(NAME example_atari_tpil
           COMMAND hoil-atari --game bricks --algo tpil --steps 4096 --episodes 2 --pretrain-epochs 1 --eval-every 4096
                   --eval-episodes 1 --out ${atari_dir}/tpil)
  set_tests_properties(example_atari_tpil PROPERTIES PASS_REGULAR_EXPRESSION
                       "TPIL's encoder on the screens for 1 epochs.*done: tpil on bricks, final eval score .*, [1-9][0-9]* queries")
  # LBC's teacher is pi_1 cloned on the screens from its play; the buffer of 5000 fills once in
  # 8192 steps, and every sample is queried.
  add_test(NAME example_atari_lbc
           COMMAND hoil-atari --game dodge --algo lbc --steps 8192 --episodes 2 --teacher-steps 300 --teacher-epochs 2 --eval-every 8192
                   --eval-episodes 1 --out ${atari_dir}/lbc)
  set_tests_properties(example_atari_lbc PROPERTIES PASS_REGULAR_EXPRESSION
                       "LBC's teacher: [0-9]+ steps of pi_1 cloned, loss .*LBC's teacher, pi_1 on the screen: cloned from [0-9]+ steps of pi_1 for 2 epochs each, agrees with the expert on [0-9.]+% of the demonstrations' steps \\(its most frequent action: [0-9.]+%\\).*done: lbc on dodge, final eval score .*, 8192 queries"
                       FIXTURES_SETUP atari_lbc)
  add_test(NAME example_atari_lbc_summary
           COMMAND /usr/bin/python3 -c "import json, sys; t = json.load(open(sys.argv[1]))['teacher']; print(t); sys.exit(0 if t['epochs'] == 2 and t['steps'] >= 300 and 0 <= t['agreement_with_expert'] <= 1 and 0 < t['expert_most_frequent_action'] <= 1 and t['score_mean'] >= 0 else 1)"
                   ${atari_dir}/lbc/summary.json)
  set_tests_properties(example_atari_lbc_summary PROPERTIES FIXTURES_REQUIRED atari_lbc)
  # A trained policy played on the games its run was evaluated on scores what the run's final
  # evaluation reported, for pi_2 of a HOIL run and for PPO-RAM; the trace has a row a step.
  set_tests_properties(example_atari_ppo PROPERTIES FIXTURES_SETUP atari_ppo)
  foreach(run iwre ppo)
    add_test(NAME example_atari_play_${run}
             COMMAND hoil-atari --game $<IF:$<STREQUAL:${run},iwre>,dodge,bricks> --algo play --policy ${atari_dir}/${run}/policy_final
                     --eval-episodes 1 --frames 5 --out ${atari_dir}/play_${run})
    set_tests_properties(example_atari_play_${run} PROPERTIES FIXTURES_REQUIRED atari_${run} FIXTURES_SETUP atari_play_${run}
                         PASS_REGULAR_EXPRESSION "game 1/1: score .*, [0-9]+ steps, [0-3] lives lost.*scores .* over 1 games")
    add_test(NAME example_atari_play_${run}_outputs
             COMMAND /usr/bin/python3 -c "import csv, json, sys; d = sys.argv[1]; run = json.load(open(d + '/${run}/summary.json')); play = json.load(open(d + '/play_${run}/summary.json')); scores = list(csv.DictReader(open(d + '/play_${run}/scores.csv'))); trace = list(csv.reader(open(d + '/play_${run}/trace.csv'))); frames = [open(d + '/play_${run}/frames/%05d.pgm' % k, 'rb').read() for k in range(1, 6)]; print('run', run['final_return_mean'], 'play', play['score_mean'], 'steps', scores[0]['steps'], 'trace rows', len(trace) - 1, 'frames', len(frames)); sys.exit(0 if play['score_mean'] == run['final_return_mean'] and len(scores) == 1 and len(trace) - 1 == int(scores[0]['steps']) and all(len(row) == 4 + 128 for row in trace) and float(scores[0]['score']) == sum(float(row[2]) for row in trace[1:]) and all(f.startswith(b'P5\\n160 210\\n255\\n') and len(f) == 15 + 160 * 210 for f in frames) and len(set(frames)) > 1 and play['frames'] == 5 else 1)"
                     ${atari_dir})
    set_tests_properties(example_atari_play_${run}_outputs PROPERTIES FIXTURES_REQUIRED atari_play_${run})
  endforeach()
  add_test(NAME example_atari_play_needs_policy COMMAND hoil-atari --game dodge --algo play --out ${atari_dir}/unused)
  set_tests_properties(example_atari_play_needs_policy PROPERTIES PASS_REGULAR_EXPRESSION "--algo play needs --policy")
  add_test(NAME example_atari_policy_without_play
           COMMAND hoil-atari --game dodge --algo ppo --policy ${atari_dir}/iwre/policy_final --out ${atari_dir}/unused)
  set_tests_properties(example_atari_policy_without_play PROPERTIES PASS_REGULAR_EXPRESSION "--policy is for --algo play")
  add_test(NAME example_atari_frames_without_play COMMAND hoil-atari --game dodge --algo expert --frames 3 --out ${atari_dir}/unused)
  set_tests_properties(example_atari_frames_without_play PROPERTIES PASS_REGULAR_EXPRESSION "--frames is for --algo play")
  add_test(NAME example_atari_play_missing_policy
           COMMAND hoil-atari --game dodge --algo play --policy ${atari_dir}/no-such-run/policy --out ${atari_dir}/unused)
  set_tests_properties(example_atari_play_missing_policy PROPERTIES PASS_REGULAR_EXPRESSION "no-such-run/policy")
  add_test(NAME example_atari_play_not_a_policy
           COMMAND hoil-atari --game dodge --algo play --policy ${atari_dir}/iwre/summary.json --out ${atari_dir}/unused)
  set_tests_properties(example_atari_play_not_a_policy PROPERTIES FIXTURES_REQUIRED atari_iwre
                       PASS_REGULAR_EXPRESSION "summary.json': not a hoil archive")
  # A policy of another game is refused before any game is played, by the game the file names:
  # climb's pi_2 has 6 actions where dodge's has 3 (the networks' signatures differ too), bricks'
  # has dodge's shape (3 actions, the RAM).
  add_test(NAME example_atari_play_other_game
           COMMAND hoil-atari --game climb --algo play --policy ${atari_dir}/iwre/policy_final --out ${atari_dir}/play_other_game)
  set_tests_properties(example_atari_play_other_game PROPERTIES FIXTURES_REQUIRED atari_iwre
                       PASS_REGULAR_EXPRESSION "policy_final.: field .environment. is .dodge \\(revision 2\\), O_L.: a policy for another environment than .climb \\(revision 1\\), O_L.")
  add_test(NAME example_atari_play_same_shape_game
           COMMAND hoil-atari --game bricks --algo play --policy ${atari_dir}/iwre/policy_final --out ${atari_dir}/play_same_shape_game)
  set_tests_properties(example_atari_play_same_shape_game PROPERTIES FIXTURES_REQUIRED atari_iwre
                       PASS_REGULAR_EXPRESSION "policy_final.: field .environment. is .dodge \\(revision 2\\), O_L.: a policy for another environment than .bricks \\(revision 1\\), O_L.")
  add_test(NAME example_atari_bad_epsilon COMMAND hoil-atari --game climb --algo iwre --pi1-epsilon 1.5 --out ${atari_dir}/unused)
  set_tests_properties(example_atari_bad_epsilon PROPERTIES PASS_REGULAR_EXPRESSION "--pi1-epsilon 1.5 is outside \\[0, 1\\]")
  # Data that would not fit in --data-memory end the run with a message, not an out-of-memory kill.
  set(atari_too_much_data hoil-atari --game dodge --algo iwre --data-memory 0.01 --out ${atari_dir}/too_much_data)
  add_test(NAME example_atari_data_memory COMMAND ${atari_too_much_data})
  set_tests_properties(example_atari_data_memory PROPERTIES PASS_REGULAR_EXPRESSION
                       "--episodes 20: the demonstrations would take more than 0.01 GB of memory \\(reached in life 1, after [0-9]+ steps\\); ask for fewer lives")
  add_test(NAME example_atari_data_memory_status COMMAND ${atari_too_much_data})
  set_tests_properties(example_atari_data_memory_status PROPERTIES WILL_FAIL TRUE)
  add_test(NAME example_atari_unknown_algo COMMAND hoil-atari --game climb --algo dagger --out ${atari_dir}/unused)
  set_tests_properties(example_atari_unknown_algo PROPERTIES PASS_REGULAR_EXPRESSION "unknown algorithm 'dagger'")
  add_test(NAME example_atari_game_and_rom COMMAND hoil-atari --game dodge --rom game.bin --algo ppo --out ${atari_dir}/unused)
  set_tests_properties(example_atari_game_and_rom PROPERTIES PASS_REGULAR_EXPRESSION "--game and --rom: give one of them")
  # ROMs (--rom) through ALE. Without ALE, --rom says how to get it. With ALE, a missing ROM is
  # named; and with -DHOIL_TEST_ROM=<a ROM ALE supports> (no ROM ships with hoil) a ROM plays
  # through the whole process: PPO trains its expert, IWRE learns from it, a killed IWRE run
  # resumes to the same end (the emulator's state is in the checkpoint).
  set(HOIL_TEST_ROM "" CACHE FILEPATH "An Atari ROM for hoil-atari's --rom tests (where ALE was found)")
  if(NOT TARGET hoil_ale)
    add_test(NAME example_atari_rom_needs_ale COMMAND hoil-atari --rom game.bin --algo ppo --out ${atari_dir}/unused)
    set_tests_properties(example_atari_rom_needs_ale PROPERTIES PASS_REGULAR_EXPRESSION
                         "--rom game.bin: this hoil-atari was built without the Arcade Learning Environment")
  else()
    add_test(NAME example_atari_rom_missing COMMAND hoil-atari --rom ${atari_dir}/no_such.bin --algo ppo --out ${atari_dir}/unused)
    set_tests_properties(example_atari_rom_missing PROPERTIES PASS_REGULAR_EXPRESSION "cannot load ROM '.*no_such.bin': no such file")
    if(HOIL_TEST_ROM)
      add_test(NAME example_atari_rom_ppo
               COMMAND hoil-atari --rom ${HOIL_TEST_ROM} --algo ppo --steps 8192 --eval-every 8192 --eval-episodes 1
                       --out ${atari_dir}/rom_ppo)
      set_tests_properties(example_atari_rom_ppo PROPERTIES PASS_REGULAR_EXPRESSION
                           "18 actions.*final eval score .*no expert given" FIXTURES_SETUP atari_rom_expert)
      set(atari_rom_brief --rom ${HOIL_TEST_ROM} --expert ${atari_dir}/rom_ppo/policy --episodes 2 --eval-episodes 1)
      add_test(NAME example_atari_rom_iwre
               COMMAND hoil-atari ${atari_rom_brief} --algo iwre --steps 4096 --pretrain-epochs 1 --eval-every 4096
                       --out ${atari_dir}/rom_iwre)
      set_tests_properties(example_atari_rom_iwre PROPERTIES PASS_REGULAR_EXPRESSION "done: iwre on .*, final eval score"
                           FIXTURES_REQUIRED atari_rom_expert)
      add_test(NAME example_atari_rom_iwre_resume
               COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_atari_rom_iwre_resume $<TARGET_FILE:hoil-atari>
                       ${atari_rom_brief} --algo iwre --steps 8192 --pretrain-epochs 1 --eval-every 4096 --checkpoint-every 1024)
      set_tests_properties(example_atari_rom_iwre_resume PROPERTIES FIXTURES_REQUIRED atari_rom_expert)
    endif()
  endif()
endif()

# hoil-mujoco: the HOIL process with any algorithm on any MuJoCo task (one unit per task).
hoil_executable(hoil-mujoco mujoco/main.cpp mujoco/task_hopper.cpp mujoco/task_walker2d.cpp mujoco/task_swimmer.cpp
                mujoco/task_reacher.cpp mujoco/task_humanoid.cpp)
target_link_libraries(hoil-mujoco PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
hoil_example_with_mpi(hoil-mujoco)
hoil_example(hoil-compare compare.cpp)
target_link_libraries(hoil-compare PRIVATE nlohmann_json::nlohmann_json)

if(HOIL_BUILD_TESTS)
  # The whole HOIL process, briefly, on Reacher: prepared once, reused by a second algorithm.
  set(mujoco_dir ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_reacher)
  set(mujoco_brief --task Reacher --steps 4096 --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-every 4096
                   --eval-episodes 2 --work ${mujoco_dir})
  # A work folder left by an earlier build with other settings would be refused, so start empty.
  set(expert_apart_dir ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_expert_apart)
  add_test(NAME example_mujoco_fresh
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${mujoco_dir} ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_swimmer ${expert_apart_dir})
  set_tests_properties(example_mujoco_fresh PROPERTIES FIXTURES_SETUP mujoco_fresh)
  # pi_2's evaluation settings do not choose the expert: it keeps its best evaluated policy on its
  # own cadence (--expert-eval-every). Two work folders prepared with --eval-every 50000 and 110000
  # hold the same expert. (When the expert was evaluated on pi_2's cadence, the first held its
  # policy of 102,400 steps and the second its final one, of 110,592.)
  foreach(every 50000 110000)
    add_test(NAME example_mujoco_expert_apart_${every}
             COMMAND hoil-mujoco --task Hopper --algo gail --steps 2048 --expert-steps 110000 --expert-eval-episodes 2
                     --pi1-steps 2048 --episodes 2 --eval-every ${every} --eval-episodes 2
                     --work ${expert_apart_dir}/${every} --out ${expert_apart_dir}/${every}/gail)
    set_tests_properties(example_mujoco_expert_apart_${every} PROPERTIES FIXTURES_REQUIRED mujoco_fresh
                         FIXTURES_SETUP mujoco_expert_apart PASS_REGULAR_EXPRESSION "done: gail on Hopper")
  endforeach()
  add_test(NAME example_mujoco_expert_apart
           COMMAND ${CMAKE_COMMAND} -E compare_files ${expert_apart_dir}/50000/expert/policy ${expert_apart_dir}/110000/expert/policy)
  set_tests_properties(example_mujoco_expert_apart PROPERTIES FIXTURES_REQUIRED mujoco_expert_apart)
  add_test(NAME example_mujoco_reacher_iwre COMMAND hoil-mujoco ${mujoco_brief} --algo iwre --out ${mujoco_dir}/iwre-1)
  set_tests_properties(example_mujoco_reacher_iwre PROPERTIES FIXTURES_REQUIRED mujoco_fresh FIXTURES_SETUP mujoco_reacher
                       PASS_REGULAR_EXPRESSION "done: iwre on Reacher, final eval return")
  add_test(NAME example_mujoco_reacher_gail_reuses COMMAND hoil-mujoco ${mujoco_brief} --algo gail --out ${mujoco_dir}/gail-1)
  set_tests_properties(example_mujoco_reacher_gail_reuses PROPERTIES FIXTURES_REQUIRED mujoco_reacher
                       PASS_REGULAR_EXPRESSION "done: gail on Reacher" FAIL_REGULAR_EXPRESSION "\\[[1-4]/4\\]")
  set_tests_properties(example_mujoco_reacher_gail_reuses PROPERTIES FIXTURES_SETUP mujoco_reacher_runs)
  # IWRE killed and resumed: pi_2, D2/g2, the query buffer (filled twice at budget 0.5) and the
  # channel's count continue bit for bit.
  add_test(NAME example_mujoco_iwre_resume
           COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_iwre_resume $<TARGET_FILE:hoil-mujoco>
                   --task Reacher --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-episodes 2 --work ${mujoco_dir}
                   --algo iwre --steps 24576 --budget 0.5 --eval-every 8192 --checkpoint-every 2048)
  set_tests_properties(example_mujoco_iwre_resume PROPERTIES FIXTURES_REQUIRED mujoco_reacher)
  # The learners with their own models and rollouts (BC's epochs take no env steps, so it
  # checkpoints on a signal only).
  foreach(algo tpil gama lbc)
    add_test(NAME example_mujoco_${algo}_resume
             COMMAND hoil_test_resume ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_${algo}_resume $<TARGET_FILE:hoil-mujoco>
                     --task Reacher --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-episodes 2 --work ${mujoco_dir}
                     --algo ${algo} --steps 16384 --budget 0.5 --eval-every 8192 --checkpoint-every 2048)
    set_tests_properties(example_mujoco_${algo}_resume PROPERTIES FIXTURES_REQUIRED mujoco_reacher)
  endforeach()
  # Data-parallel over two MPI ranks (examples/process_group.hpp): IWRE trains, rank 0's summary
  # counts both ranks' steps, rank 1 writes into rank-1/; an algorithm without it is refused; a
  # 2-rank expert trains. Skipped where MPI or mpiexec is missing.
  if(TARGET hoil::mpi AND HOIL_MPIEXEC AND NOT HOIL_SANITIZE)
    set(mpi_run ${HOIL_MPIEXEC} -np 2 ${HOIL_MPIEXEC_OPTIONS})
    set(mpi_dir ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_mpi)  # beside example_compare's folder, not in it
    add_test(NAME example_mujoco_mpi_iwre
             COMMAND ${mpi_run} $<TARGET_FILE:hoil-mujoco> ${mujoco_brief} --algo iwre --out ${mpi_dir}/iwre)
    set_tests_properties(example_mujoco_mpi_iwre PROPERTIES FIXTURES_REQUIRED mujoco_reacher FIXTURES_SETUP mujoco_mpi
                         PROCESSORS 2 PASS_REGULAR_EXPRESSION "done: iwre on Reacher, final eval return")
    add_test(NAME example_mujoco_mpi_files
             COMMAND ${HOIL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/parallel/check_rank_summaries.py ${mpi_dir}/iwre 2)
    set_tests_properties(example_mujoco_mpi_files PROPERTIES FIXTURES_REQUIRED mujoco_mpi)
    add_test(NAME example_mujoco_mpi_tpil_refused
             COMMAND ${mpi_run} $<TARGET_FILE:hoil-mujoco> ${mujoco_brief} --algo tpil --out ${mpi_dir}/tpil)
    set_tests_properties(example_mujoco_mpi_tpil_refused PROPERTIES FIXTURES_REQUIRED mujoco_reacher PROCESSORS 2
                         PASS_REGULAR_EXPRESSION "data-parallel training over 2 ranks is not supported for this algorithm")
    add_test(NAME example_expert_mpi
             COMMAND ${mpi_run} $<TARGET_FILE:hoil-expert> --task Reacher --steps 8192 --eval-every 8192 --eval-episodes 2
                     --out ${CMAKE_CURRENT_BINARY_DIR}/example_expert_mpi)
    set_tests_properties(example_expert_mpi PROPERTIES PROCESSORS 2 PASS_REGULAR_EXPRESSION "done: final eval return")
    add_test(NAME example_gail_mpi
             COMMAND ${mpi_run} $<TARGET_FILE:hoil-gail> --task Reacher --demos ${expert_dir}/demos.h5 --episodes 3 --view expert
                     --steps 8192 --eval-every 8192 --eval-episodes 2 --out ${mpi_dir}/gail)
    set_tests_properties(example_gail_mpi PROPERTIES FIXTURES_REQUIRED reacher_demos PROCESSORS 2
                         PASS_REGULAR_EXPRESSION "done: final eval return")
  else()
    add_test(NAME example_mujoco_mpi_skipped
             COMMAND ${CMAKE_COMMAND} -E echo "MPI or mpiexec not found, or a sanitizer build; the examples' MPI tests are skipped")
    set_tests_properties(example_mujoco_mpi_skipped PROPERTIES SKIP_REGULAR_EXPRESSION "MPI tests are skipped")
  endif()
  add_test(NAME example_compare COMMAND hoil-compare ${mujoco_dir} --csv ${mujoco_dir}/table.csv --plot ${mujoco_dir}/curves.svg)
  set_tests_properties(example_compare PROPERTIES FIXTURES_REQUIRED mujoco_reacher_runs
                       PASS_REGULAR_EXPRESSION "Reacher +gail +1 .*\nReacher +iwre +1")
  # Bad input is refused before anything trains.
  add_test(NAME example_mujoco_other_settings COMMAND hoil-mujoco ${mujoco_brief} --data-seed 2 --algo gail --out ${mujoco_dir}/x)
  set_tests_properties(example_mujoco_other_settings PROPERTIES FIXTURES_REQUIRED mujoco_reacher
                       PASS_REGULAR_EXPRESSION "was prepared with .*choose another --work folder")
  add_test(NAME example_mujoco_other_expert_evaluations
           COMMAND hoil-mujoco ${mujoco_brief} --expert-eval-episodes 3 --algo gail --out ${mujoco_dir}/x)
  set_tests_properties(example_mujoco_other_expert_evaluations PROPERTIES FIXTURES_REQUIRED mujoco_reacher
                       PASS_REGULAR_EXPRESSION "was prepared with other settings \\(the folder vs this run\\):\n  expert_evaluations.episodes: 10 vs 3")
  add_test(NAME example_mujoco_foreign_demos
           COMMAND ${CMAKE_COMMAND} -E copy ${mujoco_dir}/demos.h5 ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_swimmer/demos.h5)
  set_tests_properties(example_mujoco_foreign_demos PROPERTIES FIXTURES_REQUIRED mujoco_reacher FIXTURES_SETUP foreign_demos)
  add_test(NAME example_mujoco_refuses_foreign_demos
           COMMAND hoil-mujoco --task Swimmer --algo iwre --steps 4096 --out ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_swimmer)
  # Without the prepare.json of the folder it came from, nothing says what made it: refused as it
  # stands (a foreign dataset beside a record of this task is refused by its views' sizes,
  # tests/data/round_trip_test.cpp).
  set_tests_properties(example_mujoco_refuses_foreign_demos PROPERTIES FIXTURES_REQUIRED foreign_demos
                       PASS_REGULAR_EXPRESSION "hoil-mujoco: work folder '.*example_mujoco_swimmer' holds demos.h5 but no prepare.json"
                       FAIL_REGULAR_EXPRESSION "\\[1/4\\]")
  # An explicit 0 is refused, not read as "the default" (which trains a whole expert).
  add_test(NAME example_mujoco_zero_expert_steps COMMAND hoil-mujoco --task Hopper --algo iwre --expert-steps 0 --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_zero_expert_steps PROPERTIES PASS_REGULAR_EXPRESSION "--expert-steps: expects a number above 0, got '0'")
  add_test(NAME example_mujoco_unknown_algo COMMAND hoil-mujoco --task Hopper --algo dagger --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_unknown_algo PROPERTIES PASS_REGULAR_EXPRESSION "unknown algorithm 'dagger'; the algorithms are iwre, gail")
  add_test(NAME example_mujoco_bad_budget COMMAND hoil-mujoco --task Hopper --algo iwre --budget 1.5 --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_bad_budget PROPERTIES PASS_REGULAR_EXPRESSION "query budget ratio 1.5 is outside \\(0, 1\\]")
  # A negative count would wrap round to 2^64 - 1 passes as an unsigned number.
  add_test(NAME example_mujoco_bad_d2_pretraining COMMAND hoil-mujoco --task Hopper --algo iwre --d2-pretraining-epochs -1 --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_bad_d2_pretraining PROPERTIES PASS_REGULAR_EXPRESSION "--d2-pretraining-epochs: expects a whole number from 0 to 18446744073709551615, got '-1'")
  add_test(NAME example_mujoco_bad_weight_bound COMMAND hoil-mujoco --task Hopper --algo iw --weight-bound nan --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_bad_weight_bound PROPERTIES PASS_REGULAR_EXPRESSION "--weight-bound: expects a finite number, got 'nan'"
                       FAIL_REGULAR_EXPRESSION "\\[1/4\\]")
  # A 0/1 switch refuses other numbers (CLI11 alone would read 2 as "on"; cli_values.hpp), in hoil-mujoco and hoil-gail.
  add_test(NAME example_mujoco_bad_switch COMMAND hoil-mujoco --task Hopper --algo iwre --adopt-latent 2 --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_bad_switch PROPERTIES PASS_REGULAR_EXPRESSION "--adopt-latent: expects 0 \\(off\\) or 1 \\(on\\), got '2'")
  add_test(NAME example_gail_bad_switch COMMAND hoil-gail --task Hopper --demos ${CMAKE_CURRENT_BINARY_DIR}/unused.h5
                                                --discriminator-decay 2 --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_gail_bad_switch PROPERTIES PASS_REGULAR_EXPRESSION "--discriminator-decay: expects 0 \\(off\\) or 1 \\(on\\), got '2'")
endif()
if(HOIL_BUILD_TESTS)
  # The reproduction runner and its plots (examples/sweep; Debian's Python with python3-matplotlib):
  # a grid of two brief cells, run again (everything skipped), plotted; bad tables are refused.
  set(HOIL_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib and numpy, for examples/sweep")
  set(sweep_dir ${CMAKE_CURRENT_BINARY_DIR}/example_sweep)
  set(sweep_tiny ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_sweep.py --binary $<TARGET_FILE:hoil-mujoco>
                 --results ${sweep_dir} --tasks Reacher --algos iwre,gail --seeds 1 --steps 4096 --jobs 2
                 -- --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-every 2048 --eval-episodes 2)
  add_test(NAME example_sweep_fresh COMMAND ${CMAKE_COMMAND} -E rm -rf ${sweep_dir})
  set_tests_properties(example_sweep_fresh PROPERTIES FIXTURES_SETUP sweep_fresh)
  add_test(NAME example_sweep_tiny COMMAND ${sweep_tiny})
  set_tests_properties(example_sweep_tiny PROPERTIES FIXTURES_REQUIRED sweep_fresh FIXTURES_SETUP sweep_done
                       PASS_REGULAR_EXPRESSION "2 of 2 cells finished; wrote .*results.csv")
  add_test(NAME example_sweep_resumes COMMAND ${sweep_tiny})
  set_tests_properties(example_sweep_resumes PROPERTIES FIXTURES_REQUIRED sweep_done FIXTURES_SETUP sweep_resumed
                       PASS_REGULAR_EXPRESSION "2 finished already \\(skipped\\), 0 to run"
                       FAIL_REGULAR_EXPRESSION "\\[1/")
  add_test(NAME example_plot COMMAND ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_plot.py --results ${sweep_dir}
                                     --tsne-points 40)
  set_tests_properties(example_plot PROPERTIES FIXTURES_REQUIRED sweep_resumed FIXTURES_SETUP sweep_plotted
                       PASS_REGULAR_EXPRESSION "\\| Reacher \\| gail \\| 0.1 \\| 1 \\|.*wrote .*table.md and 5 PNG files: curves-Reacher-budget-0.1.png, hon-Reacher-gail-budget-0.1.png, hon-Reacher-iwre-budget-0.1.png, ppo-Reacher-budget-0.1.png, tsne-Reacher.png")
  add_test(NAME example_plot_png COMMAND ${CMAKE_COMMAND} -E md5sum ${sweep_dir}/plots/curves-Reacher-budget-0.1.png
                                                                    ${sweep_dir}/plots/tsne-Reacher.png ${sweep_dir}/plots/tsne-Reacher.csv)
  set_tests_properties(example_plot_png PROPERTIES FIXTURES_REQUIRED sweep_plotted)
  # Over seeds, the table gives the sample standard deviation: 10 and 30 are 20 ± 14.1, not ± 10.
  add_test(NAME example_plot_sample_std
           COMMAND ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_plot.py --results ${PROJECT_SOURCE_DIR}/tests/sweep/two_seeds
                   --out ${CMAKE_CURRENT_BINARY_DIR}/two_seeds_plots --tsne-points 0)
  # The recorded episodes' mean length and forward speed: (100 + 300) / 2 and (0.5 + 1.5) / 2.
  set_tests_properties(example_plot_sample_std PROPERTIES PASS_REGULAR_EXPRESSION
                       "\\| Swimmer \\| iwre \\| 0.1 \\| 2 \\| 20.0 ± 14.1 \\| .* \\| 200 \\| 1.00 \\|")
  # The wall time is the median over seeds (20 s of 10, 20 and 90; their mean is 40), as the README's tables give it.
  add_test(NAME example_plot_median_wall
           COMMAND ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_plot.py --results ${PROJECT_SOURCE_DIR}/tests/sweep/three_seeds
                   --out ${CMAKE_CURRENT_BINARY_DIR}/three_seeds_plots --tsne-points 0)
  set_tests_properties(example_plot_median_wall PROPERTIES PASS_REGULAR_EXPRESSION
                       "median wall s \\|.*\\| Swimmer \\| iwre \\| 0.1 \\| 3 \\| 20.0 ± 10.0 \\| 20.0 \\| 0.070 \\| 20 \\|")
  # hoil-atari's runs make their own data: beside pi_2's training (20 s of 10, 20 and 90), the median
  # of the whole runs' (150 s of 110, 150 and 400), which the README's arcade tables give.
  add_test(NAME example_plot_whole_run
           COMMAND ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_plot.py --results ${PROJECT_SOURCE_DIR}/tests/sweep/arcade_whole_run
                   --out ${CMAKE_CURRENT_BINARY_DIR}/arcade_whole_run_plots --tsne-points 0)
  set_tests_properties(example_plot_whole_run PROPERTIES PASS_REGULAR_EXPRESSION
                       "median wall s \\| median whole-run s \\|.*\\| bricks \\| iwre \\| 0.1 \\| 3 \\| 60.0 ± 10.0 \\| 60.0 \\| 0.070 \\| 20 \\| 150 \\|")
  # A refusal with exit status 2 whose message matches `expect`, made before `out` exists
  # (refused_without_output.cmake); `args` a ;-list.
  function(hoil_refused_without_output name program out args expect)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DOUT=${out} "-DARGS=${args}" "-DEXPECT=${expect}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/refused_without_output.cmake)
  endfunction()
  # A refusal: the message (PASS_REGULAR_EXPRESSION ignores the exit status) and, as NAME_status,
  # a non-zero exit status.
  function(hoil_refusal_test name message)
    add_test(NAME ${name} COMMAND ${ARGN})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${message}")
    add_test(NAME ${name}_status COMMAND ${ARGN})
    set_tests_properties(${name}_status PROPERTIES WILL_FAIL TRUE)
  endfunction()
  # A cached dataset put in another's place (here the initial data as the demonstrations, beside
  # the folder's own prepare.json) is refused by what its file says made it.
  set(swapped_dir ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_swapped)
  add_test(NAME example_mujoco_swapped_made
           COMMAND /usr/bin/python3 -c "import os, shutil, sys; os.makedirs(sys.argv[2], exist_ok=True); shutil.copy(sys.argv[1] + '/prepare.json', sys.argv[2]); shutil.copy(sys.argv[1] + '/initial.h5', sys.argv[2] + '/demos.h5')"
                   ${mujoco_dir} ${swapped_dir})
  set_tests_properties(example_mujoco_swapped_made PROPERTIES FIXTURES_REQUIRED mujoco_reacher FIXTURES_SETUP mujoco_swapped)
  hoil_refusal_test(example_mujoco_swapped_demos
                    "demos.h5' was recorded by 'pi_1: GAIL on O_E \\(deterministic\\)', not 'PPO expert \\(deterministic\\)': it was not made by this work folder's settings"
                    hoil-mujoco --task Reacher --steps 4096 --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-every 4096
                    --eval-episodes 2 --work ${swapped_dir} --algo gail --out ${swapped_dir}/gail)
  set_tests_properties(example_mujoco_swapped_demos example_mujoco_swapped_demos_status PROPERTIES FIXTURES_REQUIRED mujoco_swapped)
  set(plot ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_plot.py --out ${CMAKE_CURRENT_BINARY_DIR}/refused_plots)
  hoil_refusal_test(example_plot_missing_csv "hoil-plot: .*no_results/results.csv: no such file"
                    ${plot} --results ${CMAKE_CURRENT_BINARY_DIR}/no_results)
  hoil_refusal_test(example_plot_malformed_csv "results.csv: line 2: column 'final_return_mean' is 'abc', not a number"
                    ${plot} --results ${PROJECT_SOURCE_DIR}/tests/sweep/malformed)
  hoil_refusal_test(example_plot_repeated_run "results.csv: line 3: the run task Swimmer, algo iwre, budget 0.1, seed 1 is also on line 2"
                    ${plot} --results ${PROJECT_SOURCE_DIR}/tests/sweep/repeated_run)
  hoil_refusal_test(example_plot_missing_final "results.csv: line 3: column 'final_return_mean' is empty"
                    ${plot} --results ${PROJECT_SOURCE_DIR}/tests/sweep/missing_final)
  hoil_refusal_test(example_plot_bad_curves "curves.csv: line 1: missing column\\(s\\) eval_return_mean"
                    ${plot} --results ${PROJECT_SOURCE_DIR}/tests/sweep/bad_curves)
  # The t-SNE refuses a missing file, a file that is not HDF5 and a malformed --policy.
  set(tsne ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_tsne.py --out ${CMAKE_CURRENT_BINARY_DIR}/refused_plots/tsne.png
           --demos ${sweep_dir}/Reacher/work/demos.h5)
  # Its coordinates table (--out's name with .csv) must not replace another file: here a run's metrics.csv.
  hoil_refusal_test(example_tsne_table_over_metrics "iwre-1/metrics.csv: exists and is not a t-SNE table"
                    ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_tsne.py --demos ${mujoco_dir}/demos.h5
                    --initial ${mujoco_dir}/initial.h5 --out ${mujoco_dir}/iwre-1/metrics.png)
  set_tests_properties(example_tsne_table_over_metrics example_tsne_table_over_metrics_status PROPERTIES
                       FIXTURES_REQUIRED mujoco_reacher_runs)
  # The scripts check hoil's seal as hoil's reader does: a byte changed in a dataset is refused.
  add_test(NAME example_flipped_dataset_made
           COMMAND /usr/bin/python3 -c "import sys; b = bytearray(open(sys.argv[1], 'rb').read()); b[len(b) // 2] ^= 1; open(sys.argv[2], 'wb').write(b)"
                   ${mujoco_dir}/initial.h5 ${CMAKE_CURRENT_BINARY_DIR}/example_flipped_initial.h5)
  set_tests_properties(example_flipped_dataset_made PROPERTIES FIXTURES_REQUIRED mujoco_reacher FIXTURES_SETUP flipped_dataset)
  hoil_refusal_test(example_tsne_flipped_dataset "example_flipped_initial.h5: checksum mismatch: the file was changed after hoil wrote it"
                    ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_tsne.py --demos ${mujoco_dir}/demos.h5
                    --initial ${CMAKE_CURRENT_BINARY_DIR}/example_flipped_initial.h5 --out ${CMAKE_CURRENT_BINARY_DIR}/refused_plots/flipped.png)
  set_tests_properties(example_tsne_flipped_dataset example_tsne_flipped_dataset_status PROPERTIES
                       FIXTURES_REQUIRED flipped_dataset)
  hoil_refusal_test(example_tsne_missing_file "hoil-tsne: .*no_such/initial.h5: no such file"
                    ${tsne} --initial ${CMAKE_CURRENT_BINARY_DIR}/no_such/initial.h5)
  hoil_refusal_test(example_tsne_foreign_file "hoil-tsne: .*malformed/results.csv: not an HDF5 file"
                    ${tsne} --initial ${PROJECT_SOURCE_DIR}/tests/sweep/malformed/results.csv)
  hoil_refusal_test(example_tsne_bad_policy "hoil-tsne: --policy 'iwre': expected NAME=FILE"
                    ${tsne} --initial ${sweep_dir}/Reacher/work/initial.h5 --policy iwre)
  set_tests_properties(example_tsne_missing_file example_tsne_missing_file_status example_tsne_foreign_file
                       example_tsne_foreign_file_status example_tsne_bad_policy example_tsne_bad_policy_status
                       PROPERTIES FIXTURES_REQUIRED sweep_done)
  # Episode lengths, endings and forward speed: a Hopper-tagged file whose answers are known (see
  # tests/sweep/write_hopper_episodes.py), and the tiny sweep's Reacher demonstrations (3 episodes,
  # each cut at Reacher's 50-step time limit, no forward speed); missing and foreign files refused.
  set(episodes ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_episodes.py)
  set(known_episodes ${CMAKE_CURRENT_BINARY_DIR}/known_episodes.h5)
  add_test(NAME example_episodes_fixture COMMAND ${HOIL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/sweep/write_hopper_episodes.py
                                                 ${known_episodes})
  set_tests_properties(example_episodes_fixture PROPERTIES FIXTURES_SETUP known_episodes)
  add_test(NAME example_episodes_known COMMAND ${episodes} known=${known_episodes}
                                               --csv ${CMAKE_CURRENT_BINARY_DIR}/known_episodes.csv)
  set_tests_properties(example_episodes_known PROPERTIES FIXTURES_REQUIRED known_episodes PASS_REGULAR_EXPRESSION
                       "known +Hopper +2 +4 \\(3-5\\) +1 +1 +6.5 \\+- 4.9 +1.75\n")
  add_test(NAME example_episodes_reacher COMMAND ${episodes} demos=${sweep_dir}/Reacher/work/demos.h5)
  set_tests_properties(example_episodes_reacher PROPERTIES FIXTURES_REQUIRED sweep_done PASS_REGULAR_EXPRESSION
                       "demos +Reacher +3 +50 \\(50-50\\) +0 +3 .* n/a\n")
  # A Hopper run's summary.json records the evaluations that chose its expert, and gives its
  # recorded episodes' mean return, length and forward speed as hoil_episodes.py reads them from
  # its occupancy.h5.
  add_test(NAME example_mujoco_summary_expert_evaluations
           COMMAND ${HOIL_PYTHON} -c "import json, sys; e = json.load(open(sys.argv[1]))['expert_evaluations']; print(e); sys.exit(0 if e == {'every': 50000, 'episodes': 2} else 1)"
                   ${expert_apart_dir}/110000/gail/summary.json)
  set_tests_properties(example_mujoco_summary_expert_evaluations PROPERTIES FIXTURES_REQUIRED mujoco_expert_apart)
  add_test(NAME example_mujoco_summary_occupancy
           COMMAND ${HOIL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/sweep/check_occupancy_summary.py ${expert_apart_dir}/110000/gail)
  set_tests_properties(example_mujoco_summary_occupancy PROPERTIES FIXTURES_REQUIRED mujoco_expert_apart)
  hoil_refusal_test(example_episodes_missing_file "hoil_episodes: .*no_such/occupancy.h5: no such file"
                    ${episodes} ${CMAKE_CURRENT_BINARY_DIR}/no_such/occupancy.h5)
  hoil_refusal_test(example_episodes_foreign_file "hoil_episodes: .*malformed/results.csv: not an HDF5 file"
                    ${episodes} ${PROJECT_SOURCE_DIR}/tests/sweep/malformed/results.csv)
  hoil_refusal_test(example_sweep_bad_budget "--budgets: 2 is outside \\(0, 1\\]"
                    ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_sweep.py --binary $<TARGET_FILE:hoil-mujoco>
                    --results ${CMAKE_CURRENT_BINARY_DIR}/unused --tasks Reacher --algos iwre --budgets 0.1,2)
  hoil_refusal_test(example_sweep_other_settings "finished with other settings .*use another --results folder"
                    ${sweep_tiny} --eval-every 4096)
  set_tests_properties(example_sweep_other_settings example_sweep_other_settings_status PROPERTIES
                       FIXTURES_REQUIRED sweep_resumed)
  # The same runner over hoil-atari (found by its --list-games): cells of a built-in game, no work
  # folder, then plotted; a name that is not one of its games is refused before anything runs.
  set(sweep_arcade_dir ${CMAKE_CURRENT_BINARY_DIR}/example_sweep_arcade)
  set(sweep_arcade ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_sweep.py --binary $<TARGET_FILE:hoil-atari>
                   --results ${sweep_arcade_dir} --algos iwre,ppo --seeds 1 --steps 4096 --jobs 2)
  add_test(NAME example_sweep_arcade_fresh COMMAND ${CMAKE_COMMAND} -E rm -rf ${sweep_arcade_dir})
  set_tests_properties(example_sweep_arcade_fresh PROPERTIES FIXTURES_SETUP sweep_arcade_fresh)
  add_test(NAME example_sweep_arcade COMMAND ${sweep_arcade} --tasks dodge
                                             -- --episodes 2 --pretrain-epochs 1 --eval-every 4096 --eval-episodes 1)
  set_tests_properties(example_sweep_arcade PROPERTIES FIXTURES_REQUIRED sweep_arcade_fresh FIXTURES_SETUP sweep_arcade_done
                       PASS_REGULAR_EXPRESSION "2 of 2 cells finished; wrote .*results.csv")
  add_test(NAME example_plot_arcade COMMAND ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_plot.py --results ${sweep_arcade_dir})
  # Both rows give a whole-run time (hoil-atari's summary.json, PPO-RAM's included).
  set_tests_properties(example_plot_arcade PROPERTIES FIXTURES_REQUIRED sweep_arcade_done
                       PASS_REGULAR_EXPRESSION "median whole-run s \\|.*\\| dodge \\| iwre \\| 0.1 \\| 1 \\|[^\n]*\\| [0-9]+ \\| [0-9]+ \\|\n\\| dodge \\| ppo \\| 0.1 \\| 1 \\|[^\n]*\\| [0-9]+ \\| [0-9]+ \\|\n.*wrote .*table.md and 3 PNG files: curves-dodge-budget-0.1.png, hon-dodge-iwre-budget-0.1.png, ppo-dodge-budget-0.1.png"
                       FAIL_REGULAR_EXPRESSION "\\| nan \\|")
  # The figure of a game that hoil-atari --algo play traced (example_atari_play_iwre's).
  set(trace ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_trace.py)
  add_test(NAME example_trace COMMAND ${trace} ${atari_dir}/play_iwre --bytes 0,1 --names runner_x,lives_left
                                      --out ${CMAKE_CURRENT_BINARY_DIR}/example_trace/trace.png)
  set_tests_properties(example_trace PROPERTIES FIXTURES_REQUIRED atari_play_iwre
                       PASS_REGULAR_EXPRESSION "hoil-trace: wrote .*example_trace/trace.png")
  hoil_refusal_test(example_trace_missing "hoil-trace: .*no_play/trace.csv: no such file \\(run hoil-atari --algo play first\\)"
                    ${trace} ${CMAKE_CURRENT_BINARY_DIR}/no_play)
  hoil_refusal_test(example_trace_bad_byte "hoil-trace: --bytes: 128 is outside the RAM's 0-127" ${trace} ${atari_dir}/play_iwre --bytes 2,128)
  hoil_refusal_test(example_trace_foreign "hoil-trace: .*trace.csv: line 1: missing column\\(s\\) step, action, reward, lives"
                    ${trace} ${PROJECT_SOURCE_DIR}/tests/sweep/foreign_trace)
  # DAgger with the brief expert as the teacher: on the full view the student reaches the expert
  # (within 3 of its return; cloning alone, iteration 0, is about 15 below, a random policy about
  # 30), and every iteration's labelled steps join the aggregate.
  add_test(NAME example_dagger_reacher
           COMMAND hoil-dagger --task Reacher --policy ${expert_dir}/policy --view full --iterations 4
                   --steps-per-iteration 2000 --epochs 10 --eval-episodes 5 --out ${expert_dir}/dagger)
  set_tests_properties(example_dagger_reacher PROPERTIES FIXTURES_REQUIRED reacher_expert FIXTURES_SETUP reacher_dagger)
  add_test(NAME example_dagger_reacher_outputs
           COMMAND /usr/bin/python3 -c "import csv, json, sys; s = json.load(open(sys.argv[1] + '/summary.json')); rows = list(csv.DictReader(open(sys.argv[1] + '/metrics.csv'))); print('expert', s['expert_return_mean'], 'student', [float(r['eval_return_mean']) for r in rows]); sys.exit(0 if len(rows) == 5 and [int(r['pairs']) for r in rows] == [2000 * (k + 1) for k in range(5)] and s['pairs'] == 10000 and s['view_size'] == 11 and abs(s['final_return_mean'] - float(rows[-1]['eval_return_mean'])) < 0.01 and s['final_return_mean'] >= s['expert_return_mean'] - 3 else 1)"
                   ${expert_dir}/dagger)
  set_tests_properties(example_dagger_reacher_outputs PROPERTIES FIXTURES_REQUIRED reacher_dagger)
  # A policy of another task is refused before the output folder exists.
  hoil_refused_without_output(example_dagger_foreign_policy hoil-dagger ${expert_dir}/dagger_foreign
                              "--task;Swimmer;--policy;${expert_dir}/policy"
                              "field 'environment' is 'Reacher, full observation': a policy for another environment than 'Swimmer, full observation'")
  set_tests_properties(example_dagger_foreign_policy PROPERTIES FIXTURES_REQUIRED reacher_expert)
  # So is a run whose labelled pairs would not fit in memory.
  hoil_refused_without_output(example_dagger_too_large hoil-dagger ${expert_dir}/dagger_too_large
                              "--game;dodge;--iterations;1000000000;--steps-per-iteration;1000000000"
                              "would keep .* GB\\); the machine has")
  hoil_refusal_test(example_dagger_unknown_view "--view: sideways not in"
                    hoil-dagger --task Reacher --policy ${expert_dir}/policy --view sideways --out ${expert_dir}/unused)
  hoil_refusal_test(example_dagger_task_without_policy "hoil-dagger: --task needs --policy"
                    hoil-dagger --task Reacher --out ${expert_dir}/unused)
  hoil_refusal_test(example_dagger_task_and_game "hoil-dagger: give one of --task and --game"
                    hoil-dagger --task Reacher --game dodge --out ${expert_dir}/unused)
  hoil_refusal_test(example_dagger_game_screen_view "hoil-dagger: --view expert: on a game the student acts on the RAM"
                    hoil-dagger --game dodge --view expert --out ${expert_dir}/unused)
  # On a game, the scripted expert teaches pi_2's RAM policy: after 6 iterations it scores at
  # least 10 times a random player's 0.3 on bricks, and hoil-atari plays its policy file to the
  # same final score on the same games.
  set(dagger_bricks ${CMAKE_CURRENT_BINARY_DIR}/example_dagger_bricks)
  add_test(NAME example_dagger_bricks
           COMMAND hoil-dagger --game bricks --iterations 6 --steps-per-iteration 4000 --eval-episodes 3 --out ${dagger_bricks})
  set_tests_properties(example_dagger_bricks PROPERTIES FIXTURES_SETUP dagger_bricks)
  add_test(NAME example_dagger_bricks_play
           COMMAND hoil-atari --game bricks --algo play --policy ${dagger_bricks}/policy --eval-episodes 3 --out ${dagger_bricks}/play)
  set_tests_properties(example_dagger_bricks_play PROPERTIES FIXTURES_REQUIRED dagger_bricks FIXTURES_SETUP dagger_bricks_play)
  add_test(NAME example_dagger_bricks_outputs
           COMMAND /usr/bin/python3 -c "import json, sys; s = json.load(open(sys.argv[1] + '/summary.json')); p = json.load(open(sys.argv[1] + '/play/summary.json')); print('dagger', s['final_return_mean'], 'best', s['best_return_mean'], 'play', p['score_mean'], 'expert', s['expert_return_mean'], p['expert_score_mean']); sys.exit(0 if s['final_return_mean'] >= 3 and p['score_mean'] == s['final_return_mean'] and p['expert_score_mean'] == s['expert_return_mean'] and s['view_size'] == 128 and s['pairs'] == 28000 else 1)"
                   ${dagger_bricks})
  set_tests_properties(example_dagger_bricks_outputs PROPERTIES FIXTURES_REQUIRED dagger_bricks_play)
  # The figure and table of hoil-dagger's runs (example_dagger_reacher's); a folder without a
  # run and a summary of another program are refused.
  set(dagger_plot ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_dagger_plot.py)
  add_test(NAME example_dagger_plot COMMAND ${dagger_plot} ${expert_dir}/dagger --out ${CMAKE_CURRENT_BINARY_DIR}/example_dagger_plot/dagger.png)
  set_tests_properties(example_dagger_plot PROPERTIES FIXTURES_REQUIRED reacher_dagger
                       PASS_REGULAR_EXPRESSION "\\| full observation \\| 1 \\| -[0-9.]+ \\| -[0-9.]+ \\| n/a \\|.*wrote .*example_dagger_plot/dagger.png")
  hoil_refusal_test(example_dagger_plot_missing "hoil-dagger-plot: .*no_dagger/summary.json: no such file \\(run hoil-dagger"
                    ${dagger_plot} ${CMAKE_CURRENT_BINARY_DIR}/no_dagger --out ${CMAKE_CURRENT_BINARY_DIR}/unused.png)
  hoil_refusal_test(example_dagger_plot_foreign "hoil-dagger-plot: .*summary.json: missing field\\(s\\) view, expert_return_mean"
                    ${dagger_plot} ${expert_dir} --out ${CMAKE_CURRENT_BINARY_DIR}/unused.png)
  set_tests_properties(example_dagger_plot_foreign example_dagger_plot_foreign_status PROPERTIES FIXTURES_REQUIRED reacher_expert)
  # A grid of one of those cells still gathers the other into the tree's CSVs.
  add_test(NAME example_sweep_gathers_earlier_grids
           COMMAND ${sweep_arcade} --tasks dodge --algos iwre --gather -- --episodes 2 --pretrain-epochs 1 --eval-every 4096 --eval-episodes 1)
  set_tests_properties(example_sweep_gathers_earlier_grids PROPERTIES FIXTURES_REQUIRED sweep_arcade_done
                       PASS_REGULAR_EXPRESSION "1 of 1 cells finished \\(and 1 of earlier grids in .*example_sweep_arcade\\)")
  hoil_refusal_test(example_sweep_unknown_game "--tasks: 'pong' is not a game of hoil-atari \\(it offers bricks, dodge, climb\\)"
                    ${sweep_arcade} --tasks dodge,pong)
  hoil_refusal_test(example_sweep_arcade_expert "--algos: hoil-atari's 'expert' scores the scripted expert and trains nothing"
                    ${sweep_arcade} --tasks dodge --algos iwre,expert)
  # hoil-mujoco's names too, before any cell runs (a grid with one unknown name ran its known cells
  # first, then failed), and a binary that is neither program.
  set(sweep_names ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_sweep.py --results ${CMAKE_CURRENT_BINARY_DIR}/unused_sweep)
  hoil_refusal_test(example_sweep_unknown_task "--tasks: 'Cheetah' is not a task of hoil-mujoco \\(it offers Hopper, Walker2d, Swimmer, Reacher, Humanoid\\)"
                    ${sweep_names} --binary $<TARGET_FILE:hoil-mujoco> --tasks Reacher,Cheetah --algos iwre)
  hoil_refusal_test(example_sweep_unknown_algo "--algos: 'dagger' is not an algorithm of hoil-mujoco \\(it trains iwre, gail,"
                    ${sweep_names} --binary $<TARGET_FILE:hoil-mujoco> --tasks Reacher --algos iwre,dagger)
  hoil_refusal_test(example_sweep_arcade_unknown_algo "--algos: 'gama' is not an algorithm of hoil-atari \\(it trains ppo, iwre,"
                    ${sweep_names} --binary $<TARGET_FILE:hoil-atari> --tasks dodge --algos gama)
  hoil_refusal_test(example_sweep_foreign_binary "is neither hoil-mujoco nor hoil-atari"
                    ${sweep_names} --binary $<TARGET_FILE:hoil-expert> --tasks Reacher --algos iwre)
  hoil_refusal_test(example_sweep_negative_seed "--seeds: seeds are whole numbers of 0 or more, got '-1'"
                    ${sweep_names} --binary $<TARGET_FILE:hoil-mujoco> --tasks Reacher --algos iwre --seeds -1)
  # The job array: its script parses, a cell outside the grid is refused, and its cells, run one by
  # one as its tasks would, then gathered, give the sequential sweep's results.
  set(sweep_script ${HOIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/hoil_sweep.py --binary $<TARGET_FILE:hoil-mujoco>)
  set(sweep_cells --tasks Reacher --algos iwre,gail --seeds 1 --steps 4096)
  set(sweep_options -- --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-every 2048 --eval-episodes 2)
  set(sweep_same ${HOIL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/sweep/same_results.py ${sweep_dir})
  set(sweep_array_dir ${CMAKE_CURRENT_BINARY_DIR}/example_sweep_array)
  set(sweep_grid ${sweep_script} --results ${sweep_array_dir} ${sweep_cells})
  hoil_refusal_test(example_sweep_cell_out_of_range "--cell 2 is outside the grid's 2 cells \\(0 to 1\\)"
                    ${sweep_grid} --cell 2 ${sweep_options})
  add_test(NAME example_sweep_array_fresh COMMAND ${CMAKE_COMMAND} -E rm -rf ${sweep_array_dir})
  set_tests_properties(example_sweep_array_fresh PROPERTIES FIXTURES_SETUP sweep_array_fresh)
  add_test(NAME example_sweep_job_array
           COMMAND ${sweep_grid} --emit-job-array ${sweep_array_dir}/array.sh ${sweep_options})
  set_tests_properties(example_sweep_job_array PROPERTIES FIXTURES_REQUIRED sweep_array_fresh FIXTURES_SETUP sweep_array
                       PASS_REGULAR_EXPRESSION "wrote .*array.sh: a Slurm job array of 2 cells \\(--array=0-1\\)")
  add_test(NAME example_sweep_job_array_parses COMMAND bash -n ${sweep_array_dir}/array.sh)
  set_tests_properties(example_sweep_job_array_parses PROPERTIES FIXTURES_REQUIRED sweep_array)
  add_test(NAME example_sweep_cell_0 COMMAND ${sweep_grid} --cell 0 ${sweep_options})
  add_test(NAME example_sweep_cell_1 COMMAND ${sweep_grid} --cell 1 ${sweep_options})
  add_test(NAME example_sweep_gather COMMAND ${sweep_grid} --gather ${sweep_options})
  add_test(NAME example_sweep_array_same COMMAND ${sweep_same} ${sweep_array_dir})
  set_tests_properties(example_sweep_cell_0 PROPERTIES FIXTURES_REQUIRED sweep_array FIXTURES_SETUP sweep_cell_0)
  set_tests_properties(example_sweep_cell_1 PROPERTIES FIXTURES_REQUIRED sweep_cell_0 FIXTURES_SETUP sweep_cell_1)
  set_tests_properties(example_sweep_gather PROPERTIES FIXTURES_REQUIRED sweep_cell_1 FIXTURES_SETUP sweep_gathered
                       PASS_REGULAR_EXPRESSION "2 of 2 cells finished; wrote .*results.csv")
  set_tests_properties(example_sweep_array_same PROPERTIES FIXTURES_REQUIRED "sweep_done;sweep_gathered")
  # The same grid over two MPI ranks gives the same results, where Open MPI's mpiexec is found
  # (MPICH's gives the ranks no shared launch id: see hoil_sweep.py).
  if(HOIL_MPIEXEC_IS_OPEN_MPI)
    set(sweep_mpi_dir ${CMAKE_CURRENT_BINARY_DIR}/example_sweep_mpi)
    add_test(NAME example_sweep_mpi_fresh COMMAND ${CMAKE_COMMAND} -E rm -rf ${sweep_mpi_dir})
    set_tests_properties(example_sweep_mpi_fresh PROPERTIES FIXTURES_SETUP sweep_mpi_fresh)
    add_test(NAME example_sweep_mpi
             COMMAND ${HOIL_MPIEXEC} -np 2 ${HOIL_MPIEXEC_OPTIONS} ${sweep_script} --results ${sweep_mpi_dir} ${sweep_cells} --jobs 1 ${sweep_options})
    set_tests_properties(example_sweep_mpi PROPERTIES FIXTURES_REQUIRED sweep_mpi_fresh FIXTURES_SETUP sweep_mpi_done
                         PASS_REGULAR_EXPRESSION "2 of 2 cells finished; wrote .*results.csv")
    add_test(NAME example_sweep_mpi_same COMMAND ${sweep_same} ${sweep_mpi_dir})
    set_tests_properties(example_sweep_mpi_same PROPERTIES FIXTURES_REQUIRED "sweep_done;sweep_mpi_done")
  else()
    add_test(NAME example_sweep_mpi_skipped
             COMMAND ${CMAKE_COMMAND} -E echo "example_sweep_mpi skipped: no Open MPI mpiexec (HOIL_MPIEXEC is '${HOIL_MPIEXEC}')")
    set_tests_properties(example_sweep_mpi_skipped PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: no Open MPI")
  endif()
endif()

if(HOIL_BUILD_TESTS)
  # Command-line values a program reads without loss or not at all (cli_values.hpp), and output
  # folders it never puts over a finished run (output_folder.hpp): each refused with exit status
  # 2 and its reason before anything is computed or created.
  set(refused ${CMAKE_CURRENT_BINARY_DIR}/example_refused)
  set(expert_brief --task Reacher --steps 64)
  hoil_refusal_test(example_cli_negative_seed "--seed: expects a whole number from 0 to 18446744073709551615, got '-1'"
                    hoil-expert ${expert_brief} --seed -1 --out ${refused}/seed)
  hoil_refusal_test(example_cli_overflowing_steps "--steps: expects a whole number from 0 to 18446744073709551615"
                    hoil-expert --task Reacher --steps 99999999999999999999999 --out ${refused}/steps)
  hoil_refusal_test(example_cli_zero_steps "--steps: expects a number above 0, got '0'"
                    hoil-expert --task Reacher --steps 0 --out ${refused}/zero)
  hoil_refusal_test(example_cli_threads "--threads: expects 1 to 256 threads, got '100000'"
                    hoil-expert ${expert_brief} --threads 100000 --out ${refused}/threads)
  hoil_refusal_test(example_cli_on_off "--normalize-rewards: expects 0 \\(off\\) or 1 \\(on\\), got '2'"
                    hoil-expert ${expert_brief} --normalize-rewards 2 --out ${refused}/switch)
  hoil_refusal_test(example_cli_nan "--data-memory: expects a finite number, got 'nan'"
                    hoil-atari --game bricks --algo iwre --data-memory nan --out ${refused}/nan)
  hoil_refusal_test(example_cli_option_as_value "--algo: got '--budget', which is an option: give --algo its value first"
                    hoil-mujoco --task Reacher --algo --budget 0.1 --out ${refused}/value)
  hoil_refusal_test(example_cli_short_option_as_value "--out: got '-h', which is an option: give --out its value first"
                    hoil-expert ${expert_brief} --out -h)
  # A count is read in decimal (CLI11 alone reads 010 as octal 8).
  add_test(NAME example_cli_decimal_seed
           COMMAND hoil-expert --task Reacher --steps 64 --eval-every 64 --eval-episodes 1 --seed 010 --out ${refused}/decimal)
  add_test(NAME example_cli_decimal_seed_recorded
           COMMAND /usr/bin/python3 -c "import json, sys; s = json.load(open(sys.argv[1])); print('seed', s['seed']); sys.exit(0 if s['seed'] == 10 else 1)"
                   ${refused}/decimal/summary.json)
  set_tests_properties(example_cli_decimal_seed PROPERTIES FIXTURES_SETUP decimal_seed)
  set_tests_properties(example_cli_decimal_seed_recorded PROPERTIES FIXTURES_REQUIRED decimal_seed)
  hoil_refused_without_output(example_cli_out_in_cached_expert hoil-mujoco ${refused}/work/expert
                              "--task;Reacher;--algo;iwre;--work;${refused}/work"
                              "is inside the work folder's expert/, which caches that policy")
  hoil_refusal_test(example_cli_out_under_a_file "--out '.*fresh_outputs.cmake/run': cannot make it a folder"
                    hoil-expert ${expert_brief} --out ${CMAKE_CURRENT_SOURCE_DIR}/fresh_outputs.cmake/run)
  # hoil-compare names the file and the field it cannot read.
  add_test(NAME example_compare_foreign_summary_made
           COMMAND /usr/bin/python3 -c "import json, os, sys; os.makedirs(sys.argv[1], exist_ok=True); json.dump({'task': 'Hopper', 'algo': 'iwre', 'final_return_mean': 'high'}, open(sys.argv[1] + '/summary.json', 'w'))"
                   ${refused}/compare/run)
  set_tests_properties(example_compare_foreign_summary_made PROPERTIES FIXTURES_SETUP foreign_summary)
  hoil_refusal_test(example_compare_foreign_summary "hoil-compare: '.*run/summary.json': field 'final_return_mean' is missing or not a number"
                    hoil-compare ${refused}/compare)
  set_tests_properties(example_compare_foreign_summary example_compare_foreign_summary_status PROPERTIES FIXTURES_REQUIRED foreign_summary)
  # A finished run's folder, and a dataset that exists, are not written over.
  hoil_refusal_test(example_cli_finished_run "holds a finished run \\(its summary.json\\): choose another --out"
                    hoil-expert --task Reacher --steps 4096 --eval-every 4096 --eval-episodes 2 --out ${expert_dir})
  set_tests_properties(example_cli_finished_run example_cli_finished_run_status PROPERTIES FIXTURES_REQUIRED reacher_expert)
  # hoil-compare counts a run given twice (its folder and a folder above it) once, and refuses to
  # write into a run's folder (--csv there replaced its metrics.csv, --plot its summary.json).
  add_test(NAME example_compare_run_given_twice COMMAND hoil-compare ${mujoco_dir} ${mujoco_dir}/iwre-1)
  set_tests_properties(example_compare_run_given_twice PROPERTIES FIXTURES_REQUIRED mujoco_reacher_runs
                       PASS_REGULAR_EXPRESSION "Reacher +iwre +1 ")
  hoil_refusal_test(example_compare_into_a_run "metrics.csv' is in a run's folder \\(beside its summary.json\\); write it elsewhere"
                    hoil-compare ${mujoco_dir} --csv ${mujoco_dir}/iwre-1/metrics.csv)
  set_tests_properties(example_compare_into_a_run example_compare_into_a_run_status PROPERTIES FIXTURES_REQUIRED mujoco_reacher_runs)
  # More copies than --steps fill would run far past --steps: refused.
  hoil_refusal_test(example_expert_too_many_copies "--copies 1000: one rollout of 1000 copies takes 2048000 steps \\(2048 each\\), more than --steps 4096 \\(which fills 2\\)"
                    hoil-expert --task Reacher --steps 4096 --copies 1000 --out ${CMAKE_CURRENT_BINARY_DIR}/unused_expert)
  # The programs without a resume refuse any run's folder: an unfinished run (its checkpoint and
  # metrics.csv) would lose its files to hoil-dagger's, as a finished one to the ratio demo's.
  set(unfinished_dir ${CMAKE_CURRENT_BINARY_DIR}/example_unfinished_run)
  add_test(NAME example_unfinished_run_made
           COMMAND /usr/bin/python3 -c "import os, sys; os.makedirs(sys.argv[1], exist_ok=True); [open(os.path.join(sys.argv[1], n), 'a').close() for n in ('checkpoint', 'metrics.csv')]"
                   ${unfinished_dir})
  set_tests_properties(example_unfinished_run_made PROPERTIES FIXTURES_SETUP unfinished_run)
  hoil_refusal_test(example_dagger_occupied_folder "holds another run's checkpoint: choose another --out"
                    hoil-dagger --game dodge --iterations 1 --steps-per-iteration 500 --eval-episodes 1 --out ${unfinished_dir})
  set_tests_properties(example_dagger_occupied_folder example_dagger_occupied_folder_status PROPERTIES
                       FIXTURES_REQUIRED unfinished_run)
  hoil_refusal_test(example_density_ratio_occupied_folder "holds a finished run \\(its summary.json\\)"
                    hoil-density-ratio-demo --steps 50 --out ${expert_dir})
  set_tests_properties(example_density_ratio_occupied_folder example_density_ratio_occupied_folder_status PROPERTIES
                       FIXTURES_REQUIRED reacher_expert)
  hoil_refusal_test(example_cli_existing_dataset "--out '.*demos.h5' exists: choose another name"
                    hoil-collect --task Reacher --policy ${expert_dir}/policy --episodes 1 --out ${expert_dir}/demos.h5)
  set_tests_properties(example_cli_existing_dataset example_cli_existing_dataset_status PROPERTIES FIXTURES_REQUIRED reacher_demos)
  # A --out that cannot be written is refused before the episodes are recorded, not after.
  hoil_refusal_test(example_collect_folder_as_out "'.*unused_collect/' is a folder, not a file name"
                    hoil-collect --task Reacher --policy ${expert_dir}/policy --episodes 1 --out ${CMAKE_CURRENT_BINARY_DIR}/unused_collect/)
  set_tests_properties(example_collect_folder_as_out example_collect_folder_as_out_status PROPERTIES FIXTURES_REQUIRED reacher_expert)
  hoil_refusal_test(example_collect_too_many_episodes "--episodes 1000000000000: episodes of up to 50 steps, kept in memory \\(.* GB\\); the machine has"
                    hoil-collect --task Reacher --policy ${expert_dir}/policy --episodes 1000000000000 --out ${CMAKE_CURRENT_BINARY_DIR}/unused_collect/demos.h5)
  set_tests_properties(example_collect_too_many_episodes example_collect_too_many_episodes_status PROPERTIES FIXTURES_REQUIRED reacher_expert)
endif()

if(HOIL_BUILD_TESTS)
  # Every example test starts from no example_* folder of an earlier ctest run
  # (fresh_outputs.cmake): a finished run's folder is refused as a new run's --out.
  add_test(NAME example_outputs_fresh
           COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/fresh_outputs.cmake)
  set_tests_properties(example_outputs_fresh PROPERTIES FIXTURES_SETUP example_outputs_fresh)
  get_property(example_tests DIRECTORY PROPERTY TESTS)
  list(REMOVE_ITEM example_tests example_outputs_fresh)
  set_property(TEST ${example_tests} APPEND PROPERTY FIXTURES_REQUIRED example_outputs_fresh)
endif()
