"""Reading and writing user files: vehicle files (:mod:`~ayd_ss.io.vehicle_file`), damper
rig data and fit files (:mod:`~ayd_ss.io.damper_files`) and measured acceleration records
(:mod:`~ayd_ss.io.signals`). This package sits above the models whose objects it reads and
writes (model, lateral, dampers, weighting); nothing below it imports it."""
