"""Time-optimal reference trajectories with the full quadrotor model by
complementary progress constraints (CPC, Foehn et al. 2021, "Time-optimal
planning for quadrotor waypoint flight", Science Robotics).

A build-time tool, not part of the model IR: ``python -m lolnmpc_codegen.cpc``
solves one nonlinear program per case with IPOPT and writes
``generated/trajectories/cpc_<shape>_<n>g.csv`` plus ``cpc_report.json``.
"""
