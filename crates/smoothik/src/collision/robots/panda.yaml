# Franka Emika Panda (built-in, modified DH), arm links 0-7 without the hand.
# Spheres fitted by benchmarks/fit_builtin_proxies.py to the collision meshes of
# example-robot-data 6.0.0, panda_description/urdf/panda.urdf,
# k = 10 spheres per mesh, margin = 0.0 m. Every point within the margin of
# each mesh surface lies in its spheres (proven per triangle); link offsets on
# the DH frames found by FK comparison with the URDF (docs/collision.md).
#   panda_link0: link0.stl: 10 spheres, spacing 0.0051 m, 53 repairs
#   panda_link1: link1.stl: 10 spheres, spacing 0.0051 m, 74 repairs
#   panda_link2: link2.stl: 6 spheres, spacing 0.0051 m, 46 repairs
#   panda_link3: link3.stl: 10 spheres, spacing 0.0048 m, 39 repairs
#   panda_link4: link4.stl: 10 spheres, spacing 0.0049 m, 59 repairs
#   panda_link5: link5.stl: 10 spheres, spacing 0.0060 m, 84 repairs
#   panda_link6: link6.stl: 10 spheres, spacing 0.0038 m, 25 repairs
#   panda_link7: link7.stl: 10 spheres, spacing 0.0029 m, 41 repairs
robot: panda
links:
  - {name: panda_link0, frame: 0}
  - {name: panda_link1, frame: 1, parent: panda_link0}
  - {name: panda_link2, frame: 2, parent: panda_link1}
  - {name: panda_link3, frame: 3, parent: panda_link2}
  - {name: panda_link4, frame: 4, parent: panda_link3}
  - {name: panda_link5, frame: 5, parent: panda_link4}
  - {name: panda_link6, frame: 6, parent: panda_link5}
  - {name: panda_link7, frame: 7, parent: panda_link6}
collision_spheres:
  panda_link0:
    - {center: [-0.0336697, 0.0006106, 0.0785159], radius: 0.063137}
    - {center: [-0.001154, -0.0002378, 0.079243], radius: 0.083126}
    - {center: [0.0116794, -0.0050141, 0.046444], radius: 0.080475}
    - {center: [-0.0577253, 0.0339415, 0.039932], radius: 0.071815}
    - {center: [-0.0631711, -0.0371382, 0.0393222], radius: 0.066668}
    - {center: [0.0077746, 0.0549758, 0.0156721], radius: 0.055110}
    - {center: [-0.1106861, 0.021486, 0.0153427], radius: 0.058442}
    - {center: [-0.1126881, -0.0333054, 0.0287742], radius: 0.053617}
    - {center: [-0.0076729, -0.0709826, 0.0149415], radius: 0.044432}
    - {center: [-0.0891737, -0.0060133, 0.0689183], radius: 0.029355}
  panda_link1:
    - {center: [0.0046854, 0.0052288, -0.1465345], radius: 0.069622}
    - {center: [0.0010953, -0.0155402, -0.1513372], radius: 0.068579}
    - {center: [-0.0027664, -0.012543, -0.0754975], radius: 0.066841}
    - {center: [-0.011265, 0.0082572, -0.1502126], radius: 0.066048}
    - {center: [-0.0006442, -0.020227, -0.0362878], radius: 0.063669}
    - {center: [0.000189, -0.024528, -0.0024526], radius: 0.063237}
    - {center: [0.0007363, -0.0591771, -0.048667], radius: 0.062716}
    - {center: [0.0011019, -0.0357404, -0.0946383], radius: 0.061838}
    - {center: [0.0005973, -0.0692612, -0.016895], radius: 0.059493}
    - {center: [-0.0005928, -0.0740027, 0.0023575], radius: 0.059460}
  panda_link2:
    - {center: [0.0019603, -0.1444829, 0.0044111], radius: 0.077990}
    - {center: [0.0004039, -0.0102508, 0.0314544], radius: 0.073183}
    - {center: [-0.0014297, -0.0676156, 0.0133238], radius: 0.066048}
    - {center: [0.001121, -0.0443335, 0.0625092], radius: 0.060745}
    - {center: [-0.0011839, -0.000927, 0.0779184], radius: 0.058537}
    - {center: [0.0002155, -0.0892699, 0.0437482], radius: 0.059322}
  panda_link3:
    - {center: [0.0943387, -0.0031374, -0.0536836], radius: 0.013324}
    - {center: [0.0106999, 0.0513834, -0.0999316], radius: 0.017181}
    - {center: [0.0329264, 0.0179614, -0.05145], radius: 0.074263}
    - {center: [0.0750998, 0.018691, -0.0051329], radius: 0.067696}
    - {center: [0.0600938, 0.042858, -0.0214527], radius: 0.061904}
    - {center: [0.0032797, 0.0001333, -0.0976454], radius: 0.064200}
    - {center: [0.0822627, 0.0607087, -0.0020798], radius: 0.058449}
    - {center: [0.0008206, 0.0010528, -0.0678355], radius: 0.058356}
    - {center: [0.0207261, -0.0092374, 0.0099527], radius: 0.007391}
    - {center: [0.0599368, -0.0242059, -0.1021139], radius: 0.003014}
  panda_link4:
    - {center: [-0.0575587, 0.0895838, 0.0297806], radius: 0.057596}
    - {center: [-0.0456822, 0.0427398, 0.0206285], radius: 0.069069}
    - {center: [-0.0212037, 0.0179415, 0.0478879], radius: 0.068484}
    - {center: [-0.0012044, 0.0017451, 0.0356425], radius: 0.068904}
    - {center: [-0.0255758, 0.0512673, 0.020963], radius: 0.064977}
    - {center: [-0.0434788, -0.0092053, 0.0026066], radius: 0.026446}
    - {center: [-0.0876998, 0.1009076, -0.0006433], radius: 0.059258}
    - {center: [-0.0874186, 0.0554346, 0.0008831], radius: 0.054024}
    - {center: [-0.0009042, 0.0004831, 0.0728138], radius: 0.051323}
    - {center: [-0.0612415, 0.0981598, -0.019944], radius: 0.050297}
  panda_link5:
    - {center: [0.0266597, 0.0878314, -0.1757133], radius: 0.000715}
    - {center: [-0.0005225, 0.0546996, -0.1211109], radius: 0.069701}
    - {center: [0.0000323, 0.0260293, -0.185734], radius: 0.070126}
    - {center: [0.0009074, 0.0184837, -0.1378572], radius: 0.066595}
    - {center: [-0.0006503, 0.0693966, -0.0517841], radius: 0.066929}
    - {center: [0.0002226, 0.0635714, 0.0036658], radius: 0.068767}
    - {center: [0.0000754, 0.0001013, -0.2240149], radius: 0.065973}
    - {center: [0.001845, 0.0344886, -0.0613829], radius: 0.062284}
    - {center: [-0.0005079, 0.0467434, -0.021996], radius: 0.062457}
    - {center: [0.0046631, 0.0237176, -0.0947136], radius: 0.059733}
  panda_link6:
    - {center: [0.0259241, 0.0147945, 0.013175], radius: 0.059617}
    - {center: [0.0883705, 0.022594, -0.0068256], radius: 0.053467}
    - {center: [0.0717257, 0.0367464, 0.0025832], radius: 0.058299}
    - {center: [0.0605482, -0.0141198, 0.0048271], radius: 0.056204}
    - {center: [0.0344914, -0.0284904, 0.0178061], radius: 0.052127}
    - {center: [-0.0048122, -0.0258336, 0.0115237], radius: 0.043361}
    - {center: [-0.0114359, 0.0037165, 0.0136264], radius: 0.050389}
    - {center: [0.0936407, -0.0201037, 0.0119503], radius: 0.047884}
    - {center: [0.107846, -0.0293109, -0.0089673], radius: 0.039955}
    - {center: [0.0832845, -0.0318586, -0.0219004], radius: 0.033114}
  panda_link7:
    - {center: [-0.0279153, 0.0046034, 0.0836848], radius: 0.038051}
    - {center: [0.0072262, -0.0260213, 0.0833028], radius: 0.037595}
    - {center: [0.0267893, -0.0200103, 0.0620312], radius: 0.019303}
    - {center: [0.0274243, 0.010054, 0.0794227], radius: 0.039386}
    - {center: [-0.0239874, 0.0247441, 0.0614981], radius: 0.017403}
    - {center: [0.001776, 0.0238476, 0.0766376], radius: 0.036837}
    - {center: [-0.0156471, -0.019122, 0.0720796], radius: 0.034980}
    - {center: [0.0212504, 0.0440383, 0.0800324], radius: 0.027428}
    - {center: [0.0553193, 0.0370956, 0.0828065], radius: 0.029681}
    - {center: [0.0372813, 0.0636179, 0.0853291], radius: 0.022605}
# Pairs whose meshes provably never meet (benchmarks/never_pairs.py): least mesh
# distance on a 3-degree grid of the two joints between them > the bound.
#   panda_link0 - panda_link2: 123.9 mm > 10.5 mm
#   panda_link1 - panda_link3: 125.8 mm > 16.5 mm
#   panda_link2 - panda_link4: 47.2 mm > 11.8 mm
#   panda_link3 - panda_link5: 50.3 mm > 24.3 mm
#   panda_link4 - panda_link6: 136.3 mm > 7.4 mm
self_collision_ignore:
  panda_link0: [panda_link2]
  panda_link1: [panda_link3]
  panda_link2: [panda_link4]
  panda_link3: [panda_link5]
  panda_link4: [panda_link6]
