# Stacking (face-on-face): a cylindrical peg of radius 15 mm set down flat onto a plate of
# radius 40 mm, 10 mm thick (Shekhar & Khatib, section 4.1): guarded move until contact,
# then force control along the plate normal and zero moment about two axes in the contact
# plane, with the reference point at the centre of the peg's bottom face, until the faces
# are flush.
#
# What `finemotion zones data/tasks/stacking.yaml` should conclude: nothing - it refuses
# the task with exit code 2, because a stacking task has no hole and so no entry zones.
# The file is there for the planner and the simulator. The 1 mm position uncertainty is
# harmless here (the peg lands well inside the plate); the 1 deg tilt is what the zero-
# moment phase must remove, and mu = 0.4 keeps the peg from sliding while it does.

finemotion: 1
task: stacking
dimension: 3

peg:
  shape: cylinder
  radius: 15 mm
  length: 60 mm
  mass: 0.2 kg

base:                  # the part under the peg (not `hole`: nothing goes into it)
  shape: plate         # a disc in 3D (a segment in 2D)
  radius: 40 mm        # of its top face
  depth: 10 mm         # thickness

contact:
  friction: 0.4

uncertainty:
  position: 1 mm
  orientation: 1 deg   # tilt of the peg's bottom face relative to the plate's top face

# How the task is run: robot, controller, limits, success. All four are optional; written
# out here with their default values (docs/task-file.md says why these).
# robot: free          # or puma560, arm7, or a URDF file relative to this one
# controller: {rate: 1000 Hz, kvf_force: 20 1/s, kvf_moment: 20 1/s}
# limits: {force: 20 N, moment: 1 N m, time: 10 s}
# success: {sliding: 1 mm, flush_tilt: 0.0035 rad}  # a stacking task's criteria
