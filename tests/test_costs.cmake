# Read by ctest after the discovered gtest tests are defined: the longest tests' run times on
# this kind of 2-core machine (seconds, one thread each), so that `ctest -j2` on a clean build,
# which has no timings of its own yet, starts them first instead of last (measured: 303 s for the
# suite in declaration order, these tests last). ctest passes over a name that no longer exists.
macro(isph_test_cost name seconds)
  set_tests_properties("${name}" PROPERTIES COST ${seconds})
endmacro()
isph_test_cost([=[Schemes/PressureNoise.SloshingCaseFileWallPressureIsSmoothOverItsDuration/cq  # GetParam() = "cq"]=] 112)
isph_test_cost([=[Schemes/PressureNoise.SloshingCaseFileWallPressureIsSmoothOverItsDuration/conventional  # GetParam() = "conventional"]=] 81)
isph_test_cost(Sloshing.LeftWallElevationConvergesToTheLinearSolution 47)
isph_test_cost(Sloshing.ThePressureAtTheStepsMidpointKeepsTheFreeModesAmplitude 31)
isph_test_cost(SolitaryWave.CrestKeepsItsHeightAndCelerityOverTenDepths 38)
isph_test_cost(Sloshing.CqSchemeFollowsTheLinearSolution 19)
isph_test_cost([=[Schemes/LobovskyScheme.SensorOneAndVolume/cq  # GetParam() = cq to t sqrt(g/H) = 8]=] 13)
isph_test_cost([=[Schemes/PressureNoise.SloshingWallPressureIsSmoothOnThePapersSettings/cq  # GetParam() = "cq"]=] 11)
