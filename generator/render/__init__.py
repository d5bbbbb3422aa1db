"""Stage 5 — from the model to files in memory, then to disk: what the templates see (view,
hardware_view, bringup_view, posture_view, kinematics_view, posture_kinematics_view,
parameters, controller_docs; the URDF's top-level elements read from their texts:
body_elements), the one
Jinja environment (environment), clang-format and its cache of layouts (formatter), which
template makes which file (plan), the pictures (plot, posture_plot, and saturation_plot: the
scaled vs clamped saturation case), every output set (assemble), the atomic writes with a
manifest (output) and what an output folder was generated from, to skip describing unchanged
robots (fresh).

May use: generator.base, generator.source, generator.model, generator.kinematics.
"""
