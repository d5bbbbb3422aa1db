"""Stage 4 — the wheel kinematics and their proofs: geometry measured in the URDF
(wheel_geometry, wheel_extent), the no-slip physics (wheel_physics), the tolerance model
(tolerances), each drive type's no-slip rows, parameters and CasADi IK/FK function (drives),
the fixed-geometry kinematics and their checks (derive), and for wheels on legs the symbolic
chains, J(q) and its proof (chains, posture, posture_report) with CasADi's code (casadi_code).

May use: generator.base, generator.source, generator.model.
"""
