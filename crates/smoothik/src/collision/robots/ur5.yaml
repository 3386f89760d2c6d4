# Universal Robots UR5 (built-in, standard DH).
# Spheres fitted by benchmarks/fit_builtin_proxies.py to the collision meshes of
# example-robot-data 6.0.0, ur_description/urdf/ur5_robot.urdf,
# k = 10 spheres per mesh, margin = 0.0 m. Every point within the margin of
# each mesh surface lies in its spheres (proven per triangle); link offsets on
# the DH frames found by FK comparison with the URDF (docs/collision.md).
#   base_link: base.stl: 10 spheres, spacing 0.0037 m, 58 repairs
#   shoulder_link: shoulder.stl: 10 spheres, spacing 0.0035 m, 23 repairs
#   upper_arm_link: upperarm.stl: 10 spheres, spacing 0.0090 m, 85 repairs
#   forearm_link: forearm.stl: 10 spheres, spacing 0.0080 m, 107 repairs
#   wrist_1_link: wrist1.stl: 10 spheres, spacing 0.0024 m, 31 repairs
#   wrist_2_link: wrist2.stl: 10 spheres, spacing 0.0024 m, 26 repairs
#   wrist_3_link: wrist3.stl: 10 spheres, spacing 0.0018 m, 30 repairs
robot: ur5
links:
  - {name: base_link, frame: 0, offset: [0, 0, 0, 0, 0, 1, 0]}
  - {name: shoulder_link, frame: 1, parent: base_link, offset: [0, 0, 0, 0, 0, 1, 0]}
  - {name: upper_arm_link, frame: 2, parent: shoulder_link, offset: [0, 0, 0.13585, 0.499999999999, -0.500000000001, -0.500000000001, 0.499999999999]}
  - {name: forearm_link, frame: 3, parent: upper_arm_link, offset: [0, 0, 0.01615, 0.499999999999, -0.500000000001, -0.500000000001, 0.499999999999]}
  - {name: wrist_1_link, frame: 4, parent: forearm_link, offset: [0, 0, -0.093, 0.707106781186, 0, 0, 0.707106781187]}
  - {name: wrist_2_link, frame: 5, parent: wrist_1_link, offset: [0, 0, -0.094650000001, 0, 0, 0, 1]}
  - {name: wrist_3_link, frame: 6, parent: wrist_2_link, offset: [0, 0, -0.082300000002, 0.707106781184, 0, 0, 0.707106781189]}
collision_spheres:
  base_link:
    - {center: [-0.0455857, 0.0366398, 0.0062], radius: 0.032197}
    - {center: [-0.0012088, 0.0613028, 0.0047539], radius: 0.034255}
    - {center: [-0.0004252, 0.0100847, 0.0137999], radius: 0.033083}
    - {center: [0.0434913, 0.0392401, 0.0064383], radius: 0.032663}
    - {center: [-0.0533419, -0.0070245, 0.0050001], radius: 0.034475}
    - {center: [0.0539621, -0.0038886, 0.0042462], radius: 0.033983}
    - {center: [0.0019511, -0.0238984, 0.0115847], radius: 0.032693}
    - {center: [0.0000234, -0.079701, 0.0068818], radius: 0.033184}
    - {center: [0.0380035, -0.0433493, 0.009], radius: 0.030731}
    - {center: [-0.0358415, -0.0444455, 0.009], radius: 0.032292}
  shoulder_link:
    - {center: [0.0048256, 0.021032, -0.015273], radius: 0.082169}
    - {center: [-0.0095326, -0.0195411, -0.0220198], radius: 0.068024}
    - {center: [0.0437962, -0.0345128, -0.0214106], radius: 0.046055}
    - {center: [-0.0285158, 0.0356973, 0.024821], radius: 0.054985}
    - {center: [0.0354881, 0.0344784, 0.0419219], radius: 0.039939}
    - {center: [0.028885, -0.0174674, 0.0438741], radius: 0.037379}
    - {center: [-0.0322487, -0.0216798, 0.042862], radius: 0.033638}
    - {center: [-0.0275485, -0.0039456, 0.0495458], radius: 0.030608}
    - {center: [0.0110585, 0.0545909, 0.0568341], radius: 0.021052}
    - {center: [0.0047968, -0.0409662, 0.031045], radius: 0.032506}
  upper_arm_link:
    - {center: [-0.007742, -0.0241882, 0.011936], radius: 0.083198}
    - {center: [0.0029448, -0.008948, 0.4236837], radius: 0.084803}
    - {center: [-0.0072233, 0.0189749, 0.0123059], radius: 0.077698}
    - {center: [0.0002977, 0.0005146, 0.3208889], radius: 0.072576}
    - {center: [0.0299488, 0.0060225, 0.1040393], radius: 0.060499}
    - {center: [-0.0117109, -0.0011795, 0.1102047], radius: 0.063514}
    - {center: [-0.0042216, 0.0098404, 0.3708786], radius: 0.062732}
    - {center: [-0.0005889, 0.0476753, 0.4219038], radius: 0.058814}
    - {center: [-0.0003266, 0.0005209, 0.2341535], radius: 0.063647}
    - {center: [-0.0001789, 0.0006697, 0.1691241], radius: 0.059090}
  forearm_link:
    - {center: [-0.0023777, -0.0033111, 0.3781283], radius: 0.067562}
    - {center: [0.0009297, 0.0039344, 0.0305536], radius: 0.063548}
    - {center: [0.0005811, 0.015802, 0.3973268], radius: 0.047967}
    - {center: [0.0268391, 0.0268697, 0.0092501], radius: 0.049907}
    - {center: [0.0011583, 0.0363809, -0.0256976], radius: 0.054412}
    - {center: [-0.0004181, 0.0000919, 0.1663146], radius: 0.056165}
    - {center: [0.0000422, -0.0001421, 0.3027795], radius: 0.044953}
    - {center: [-0.0000116, -0.000103, 0.2425744], radius: 0.052533}
    - {center: [-0.0312366, 0.0338919, 0.0096986], radius: 0.048226}
    - {center: [-0.0002436, 0.0001717, 0.1020957], radius: 0.044924}
  wrist_1_link:
    - {center: [0.0226393, 0.088447, 0.0330749], radius: 0.025047}
    - {center: [-0.0026715, 0.0838593, 0.0116207], radius: 0.049645}
    - {center: [-0.0019545, 0.100708, 0.0323939], radius: 0.040430}
    - {center: [-0.0283554, 0.1191147, -0.0122746], radius: 0.000841}
    - {center: [0.0275281, 0.0785457, 0.0041083], radius: 0.036875}
    - {center: [-0.0273598, 0.0592991, -0.0061868], radius: 0.023891}
    - {center: [0.0127889, 0.1025472, -0.0410001], radius: 0.035026}
    - {center: [0.0073862, 0.0570538, -0.0354121], radius: 0.035615}
    - {center: [-0.0219167, 0.0958999, -0.0371306], radius: 0.035081}
    - {center: [0.0037178, 0.1190466, -0.0193958], radius: 0.033649}
  wrist_2_link:
    - {center: [0.0032675, 0.0097633, 0.109581], radius: 0.048693}
    - {center: [-0.0008157, 0.0002996, 0.0755853], radius: 0.047034}
    - {center: [-0.0072478, 0.0279657, 0.0958678], radius: 0.038470}
    - {center: [-0.0009566, 0.0268212, 0.0869665], radius: 0.039922}
    - {center: [-0.0191923, -0.0416748, 0.0962096], radius: 0.034182}
    - {center: [0.0076944, -0.0341168, 0.1120574], radius: 0.029664}
    - {center: [0.0206816, -0.0428534, 0.0844851], radius: 0.028761}
    - {center: [0.0201411, 0.0337259, 0.0915911], radius: 0.026152}
    - {center: [-0.0038013, -0.043911, 0.0641629], radius: 0.019052}
    - {center: [0.0338353, -0.0250462, 0.098829], radius: 0.008963}
  wrist_3_link:
    - {center: [0.0230658, 0.0626426, -0.0104773], radius: 0.025691}
    - {center: [-0.0204119, 0.0619211, -0.0174548], radius: 0.024281}
    - {center: [-0.0251492, 0.063359, 0.006408], radius: 0.024811}
    - {center: [0.0029668, 0.063692, -0.0270352], radius: 0.024372}
    - {center: [-0.001422, 0.0645749, -0.0061513], radius: 0.020506}
    - {center: [0.0167058, 0.0640441, 0.0223657], radius: 0.022897}
    - {center: [0.0219694, 0.0620001, 0.0067374], radius: 0.022541}
    - {center: [-0.0096603, 0.0558226, 0.0169744], radius: 0.022927}
    - {center: [-0.0070294, 0.0717112, 0.0229122], radius: 0.018476}
    - {center: [0.0011111, 0.0563629, 0.0347046], radius: 0.012659}
# Pairs whose meshes provably never meet (benchmarks/never_pairs.py): least mesh
# distance on a 3-degree grid of the two joints between them > the bound.
#   wrist_1_link - wrist_3_link: 13.4 mm > 7.1 mm
self_collision_ignore:
  wrist_1_link: [wrist_3_link]
