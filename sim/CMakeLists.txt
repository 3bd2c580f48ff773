# The simulation of the hand, the table and the objects on ODE (and on MuJoCo where the build
# found it); implements HandBackend.
set(graspctl_sim_engines ode_support.cpp ode_scene.cpp)
if(GRASPCTL_HAVE_MUJOCO)
  list(APPEND graspctl_sim_engines mujoco_model.cpp mujoco_scene.cpp)
endif()
graspctl_library(sim
  SOURCES ${graspctl_sim_engines} scene.cpp sim_backend.cpp trial.cpp trial_outcome.cpp trial_trace.cpp
    trial_parameters.cpp experiments.cpp held_hand.cpp disturbance.cpp
  DEPENDS graspctl::controller graspctl::protocol graspctl::quality PkgConfig::ODE Eigen3::Eigen
  PRIVATE_DEPENDS fmt::fmt)
if(GRASPCTL_HAVE_MUJOCO)
  target_compile_definitions(graspctl_sim PUBLIC GRASPCTL_HAVE_MUJOCO=1)
  target_link_libraries(graspctl_sim PRIVATE mujoco::mujoco)
endif()
