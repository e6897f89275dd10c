# Sample cell modelled on Wang, Tang, Yan, Gu: two ABB IRB 2400 facing each other
# across a 1.2 m section of a car white-body floor. Units: mm and degrees.
# World: origin on the floor between the robots, z up; robot 1 at -y, robot 2 at +y.
name: whitebody_dual_irb2400
seed: 1

process:
  tcp_speed_mm_s: 2000          # the paper's v = 2 m/s (air moves)
  approach_speed_mm_s: 500      # linear approach to / retract from the weld
  air_zone_mm: 20               # corner zone of air moves
  approach_zone_mm: 5           # corner zone at the approach / retract points
  reversal_time_s: 2.0          # tong reversal at a fixture transition point
  approach_distance_mm: 50      # approach and retract along the joint normal
  safety_distance_mm: 20        # TCP to fixtures
  clearance_margin_mm: 10       # whole arm and tool to part, fixtures, other robot
  grid_pitch_mm: 5
  obstacle_threshold_mm: 6
  weld_routine: generic         # or spotware (then robots[i].gun.spotdata and gundata)

robots:
  - task: T_ROB1
    urdf: ../abb_irb2400/irb2400.urdf
    flange_frame: tool0
    base_frame: {xyz_mm: [0, -1400, 0], rpy_deg: [0, 0, 90]}      # faces +y
    tool:
      name: tGun1
      tcp: {xyz_mm: [0, 0, 250]}                                 # electrode tip in tool0
      mass_kg: 12
      cog_mm: [0, 0, 100]
      geometry:                                                  # in tool0, for collision checks
        - {cylinder: {radius_mm: 70, length_mm: 150}, pose: {xyz_mm: [0, 0, 75]}}
        - {box: {size_mm: [40, 40, 90]}, pose: {xyz_mm: [0, 0, 195]}}
    gun: {close_output: doGun1Close, open_output: doGun1Open}    # this robot's own gun signals
    home_deg: [0, -30, 0, 0, 60, 0]
    accel_limits_deg_s2: [600, 600, 600, 1500, 1500, 2000]
    jerk_limits_deg_s3: [3000, 3000, 3000, 8000, 8000, 10000]
  - task: T_ROB2
    urdf: ../abb_irb2400/irb2400.urdf
    flange_frame: tool0
    base_frame: {xyz_mm: [0, 1400, 0], rpy_deg: [0, 0, -90]}      # faces -y
    tool:
      name: tGun2
      tcp: {xyz_mm: [0, 0, 250]}
      mass_kg: 12
      cog_mm: [0, 0, 100]
      geometry:
        - {cylinder: {radius_mm: 70, length_mm: 150}, pose: {xyz_mm: [0, 0, 75]}}
        - {box: {size_mm: [40, 40, 90]}, pose: {xyz_mm: [0, 0, 195]}}
    gun: {close_output: doGun2Close, open_output: doGun2Open}
    home_deg: [0, -30, 0, 0, 60, 0]
    accel_limits_deg_s2: [600, 600, 600, 1500, 1500, 2000]
    jerk_limits_deg_s3: [3000, 3000, 3000, 8000, 8000, 10000]

workpiece:                       # its pose is the work object (wobjdata uframe)
  mesh: part.stl                 # built by make_part.py
  mesh_units: mm
  pose: {xyz_mm: [0, 0, 700]}

fixtures:                        # poses in world
  - name: clamp_pillar           # between joints 10 and 11, blocks the straight move
    box: {size_mm: [20, 120, 810]}
    pose: {xyz_mm: [175, 370, 405]}
  - name: support_left
    box: {size_mm: [200, 200, 690]}
    pose: {xyz_mm: [-450, 0, 345]}
  - name: support_right
    cylinder: {radius_mm: 100, length_mm: 690}
    pose: {xyz_mm: [450, 0, 345]}

# Weld joints in the workpiece frame. normal: surface normal pointing away from the
# part (the tong points the other way). pose: 1, -1 or 0 (either). weld_time_s: 0.5.
weld_joints:
  - {id: 1, position_mm: [-500, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 2, position_mm: [-400, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 3, position_mm: [-300, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 4, position_mm: [-200, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 5, position_mm: [-100, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 6, position_mm: [-450, 200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 2 side
  - {id: 7, position_mm: [-300, 200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 2 side
  - {id: 8, position_mm: [-150, 200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 2 side
  - {id: 9, position_mm: [0, 300, 75], normal: [0, 1, 0], pose: -1}   # robot 2 wall
  - {id: 10, position_mm: [80, 300, 75], normal: [0, 1, 0], pose: -1}   # robot 2 wall (pillar between 10 and 11)
  - {id: 11, position_mm: [270, 300, 75], normal: [0, 1, 0], pose: -1}   # robot 2 wall (pillar between 10 and 11)
  - {id: 12, position_mm: [350, 300, 75], normal: [0, 1, 0], pose: -1}   # robot 2 wall
  - {id: 13, position_mm: [300, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 14, position_mm: [420, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 15, position_mm: [540, 330, 150], normal: [0, 0, 1], pose: -1}   # robot 2 lip
  - {id: 16, position_mm: [100, 200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 2 side
  - {id: 17, position_mm: [300, 200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 2 side
  - {id: 18, position_mm: [500, 200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 2 side
  - {id: 19, position_mm: [-500, -330, 150], normal: [0, 0, 1], pose: 1}   # robot 1 lip
  - {id: 20, position_mm: [-300, -330, 150], normal: [0, 0, 1], pose: 1}   # robot 1 lip
  - {id: 21, position_mm: [-100, -330, 150], normal: [0, 0, 1], pose: 1}   # robot 1 lip
  - {id: 22, position_mm: [100, -330, 150], normal: [0, 0, 1], pose: 1}   # robot 1 lip
  - {id: 23, position_mm: [300, -330, 150], normal: [0, 0, 1], pose: 1}   # robot 1 lip
  - {id: 24, position_mm: [500, -330, 150], normal: [0, 0, 1], pose: 1}   # robot 1 lip
  - {id: 25, position_mm: [-400, -300, 75], normal: [0, -1, 0], pose: 1}   # robot 1 wall
  - {id: 26, position_mm: [-150, -300, 75], normal: [0, -1, 0], pose: 1}   # robot 1 wall
  - {id: 27, position_mm: [150, -300, 75], normal: [0, -1, 0], pose: 1}   # robot 1 wall
  - {id: 28, position_mm: [400, -300, 75], normal: [0, -1, 0], pose: 1}   # robot 1 wall
  - {id: 29, position_mm: [-300, -200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 1 side
  - {id: 30, position_mm: [0, -200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 1 side
  - {id: 31, position_mm: [300, -200, 2], normal: [0, 0, 1], pose: 0}   # floor inside, robot 1 side
