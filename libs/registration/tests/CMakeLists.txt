inklearn_add_test(registration_tests
  SOURCES cpd_test.cpp register_test.cpp synth_test.cpp
  LIBS inklearn_registration)
