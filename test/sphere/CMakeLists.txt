# Tests of the sphere module (vpSphereSO3, vpFeatureSphereSO3, vpFeatureBuilderSphereSO3).
vispnmpc_add_gtest(testSphereSO3 testSphereSO3.cpp LIBS visp_sphere)
vispnmpc_add_gtest(testFeatureSphereSO3 testFeatureSphereSO3.cpp LIBS visp_sphere)
