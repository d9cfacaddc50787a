# Read by ctest after the tests are listed (TEST_INCLUDE_FILES, tests/CMakeLists.txt).
#
# COST: the longest tests' seconds (2 cores; the longer of the release and the ASan build's
# times), so that `ctest -j` starts them first. A fresh clone has no timings of earlier runs, and
# a long test that starts last finishes last, after the others are done: the release suite took
# 441 s on a cold CI and 303 s where ctest knew the timings.
#
# Label `full-length`: the full-length numeric runs (the reconstruction targets on 24 clips,
# the Slurm array that mostly waits on slurmd, TOUCH learning a tiny set, the pairing rule on
# two spins rendered in memory). They run in the release stage only (scripts/test: ctest -LE
# full-length under the sanitizers): under the sanitizers they took a third of that stage, and
# their code is what the shorter tests run (the pairing: the O2hoiPairing tests on synth-clips).
set(freehoi_full_length
  Slurm.ArrayWithARequeuedTaskMergesToTheOneMachineStore 200
  Reconstruct.TheIssuesTargetsOnTheTwentyFourClips 145
  Reconstruct.SyntheticClipsAgainstGroundTruth 75
  TouchTrain.TinySetIsLearned 40
  O2hoiPairing.ThePeriodStartsAtContactNotAtTheApproach 30)
set(freehoi_long
  Commands.EveryGraphCommandsSettingsPrintAndReadBack 65
  Reconstruct.WithoutHandFilesTheHandComesFromMediapipe 45
  ReviewServer.WithstandsHostileClients 29
  Commands.RerunReproducesTheDemoStoreByteForByte 23
  Install.InstalledBinaryRunsFromAnEmptyDirectory 23
  Reconstruct.HamersFocalConventionIsReplacedByTheCamerasFocal 22
  Reconstruct.APosePriorThatHoldsAFingerInsideTheObjectIsDropped 18)

function(freehoi_cost list label)
  set(rest ${${list}})
  while(rest)
    list(POP_FRONT rest name seconds)
    if(label)
      set_tests_properties(${name} PROPERTIES COST ${seconds} LABELS ${label})
    else()
      set_tests_properties(${name} PROPERTIES COST ${seconds})
    endif()
  endwhile()
endfunction()
freehoi_cost(freehoi_full_length full-length)
freehoi_cost(freehoi_long "")
