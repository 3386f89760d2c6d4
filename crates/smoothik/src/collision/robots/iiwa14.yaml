# KUKA LBR iiwa 14 R820 (built-in, standard DH).
# Spheres fitted by benchmarks/fit_builtin_proxies.py to the collision meshes of
# pybullet 3.2.7, pybullet_data/kuka_iiwa/model.urdf,
# k = 10 spheres per mesh, margin = 0.0 m. Every point within the margin of
# each mesh surface lies in its spheres (proven per triangle); link offsets on
# the DH frames found by FK comparison with the URDF (docs/collision.md).
#   lbr_iiwa_link_0: link_0.stl: 10 spheres, spacing 0.0060 m, 41 repairs
#   lbr_iiwa_link_1: link_1.stl: 10 spheres, spacing 0.0062 m, 38 repairs
#   lbr_iiwa_link_2: link_2.stl: 10 spheres, spacing 0.0061 m, 24 repairs
#   lbr_iiwa_link_3: link_3.stl: 10 spheres, spacing 0.0058 m, 36 repairs
#   lbr_iiwa_link_4: link_4.stl: 10 spheres, spacing 0.0053 m, 26 repairs
#   lbr_iiwa_link_5: link_5.stl: 10 spheres, spacing 0.0055 m, 31 repairs
#   lbr_iiwa_link_6: link_6.stl: 10 spheres, spacing 0.0040 m, 21 repairs
#   lbr_iiwa_link_7: link_7.stl: 10 spheres, spacing 0.0024 m, 22 repairs
robot: iiwa14
links:
  - {name: lbr_iiwa_link_0, frame: 0, offset: [0, 0, 0, 0, 0, 0, 1]}
  - {name: lbr_iiwa_link_1, frame: 1, parent: lbr_iiwa_link_0, offset: [0, 0, -0.2025, 0, 0, 0, 1]}
  - {name: lbr_iiwa_link_2, frame: 2, parent: lbr_iiwa_link_1, offset: [0, 0, 0, 0, 0, -1, 0]}
  - {name: lbr_iiwa_link_3, frame: 3, parent: lbr_iiwa_link_2, offset: [0, 0, -0.2155, 0, 0, 0, 1]}
  - {name: lbr_iiwa_link_4, frame: 4, parent: lbr_iiwa_link_3, offset: [0, 0, 0, 0, 0, 0, 1]}
  - {name: lbr_iiwa_link_5, frame: 5, parent: lbr_iiwa_link_4, offset: [0, 0, -0.2155, 0, 0, -1, 0]}
  - {name: lbr_iiwa_link_6, frame: 6, parent: lbr_iiwa_link_5, offset: [0, 0, 0, 0, 0, 1, 0]}
  - {name: lbr_iiwa_link_7, frame: 7, parent: lbr_iiwa_link_6, offset: [0, 0, -0.045, 0, 0, 0, 1]}
collision_spheres:
  lbr_iiwa_link_0:
    - {center: [0.0167145, -0.0482923, 0.0190912], radius: 0.104933}
    - {center: [-0.0763897, -0.0086987, 0.0358392], radius: 0.093624}
    - {center: [-0.0726631, 0.0033348, 0.1066973], radius: 0.089956}
    - {center: [0.0619467, 0.0049291, 0.0469853], radius: 0.079969}
    - {center: [-0.0733406, 0.0721425, 0.0389119], radius: 0.078672}
    - {center: [0.0044532, -0.0467531, 0.1072088], radius: 0.078961}
    - {center: [0.0381001, 0.0782812, 0.0171872], radius: 0.076151}
    - {center: [0.0488455, -0.0003188, 0.1230142], radius: 0.069296}
    - {center: [0.0065398, 0.0512412, 0.1192469], radius: 0.068828}
    - {center: [0.1079355, 0.0517669, 0.0036981], radius: 0.005969}
  lbr_iiwa_link_1:
    - {center: [0.0048022, -0.0204747, 0.034548], radius: 0.084564}
    - {center: [0.0259345, -0.0488286, 0.1266388], radius: 0.068045}
    - {center: [-0.0053931, -0.0653248, 0.1928197], radius: 0.073789}
    - {center: [-0.0177962, -0.0532721, 0.0970361], radius: 0.074778}
    - {center: [0.0463061, -0.0284847, 0.2119559], radius: 0.072130}
    - {center: [-0.0142978, -0.028385, 0.2558126], radius: 0.066625}
    - {center: [-0.0171448, 0.0489464, 0.0120978], radius: 0.067402}
    - {center: [-0.0530709, -0.0258496, 0.1906328], radius: 0.065360}
    - {center: [0.0598221, 0.0206745, 0.0060127], radius: 0.055644}
    - {center: [-0.0643276, -0.0157448, 0.0163018], radius: 0.053877}
  lbr_iiwa_link_2:
    - {center: [-0.0096237, 0.0101106, 0.0662368], radius: 0.077271}
    - {center: [0.0118347, 0.1516115, 0.0321751], radius: 0.073765}
    - {center: [0.0052925, -0.0389177, 0.0461688], radius: 0.075257}
    - {center: [0.0045033, 0.0016049, 0.0679517], radius: 0.073370}
    - {center: [0.0328973, -0.0076528, 0.016039], radius: 0.071855}
    - {center: [0.0201871, 0.0584578, 0.0538977], radius: 0.071608}
    - {center: [0.0016758, 0.2009815, -0.0036672], radius: 0.070147}
    - {center: [-0.0596954, -0.0116056, 0.003507], radius: 0.065864}
    - {center: [-0.024798, 0.0731843, 0.0507382], radius: 0.068902}
    - {center: [-0.0371504, 0.1662542, 0.0183998], radius: 0.058064}
  lbr_iiwa_link_3:
    - {center: [-0.0008385, 0.0010848, 0.0146977], radius: 0.071650}
    - {center: [0.0012272, 0.0610091, 0.216617], radius: 0.071045}
    - {center: [0.0055212, 0.0478868, 0.1550174], radius: 0.070586}
    - {center: [-0.0209341, 0.0192855, 0.0862272], radius: 0.066796}
    - {center: [0.0089747, 0.024181, 0.0810443], radius: 0.066123}
    - {center: [-0.0142499, -0.0258664, 0.0338345], radius: 0.064699}
    - {center: [0.0308315, -0.0108638, 0.0359376], radius: 0.062790}
    - {center: [-0.0425215, 0.0182065, 0.2137163], radius: 0.053227}
    - {center: [-0.0028933, 0.0158335, 0.2566404], radius: 0.051593}
    - {center: [0.0415196, 0.014588, 0.2197989], radius: 0.051739}
  lbr_iiwa_link_4:
    - {center: [-0.0009572, 0.1348374, 0.0281018], radius: 0.074308}
    - {center: [0.0138067, -0.0089652, 0.0469308], radius: 0.073746}
    - {center: [-0.0107044, 0.0343834, 0.0515593], radius: 0.070313}
    - {center: [-0.0135776, -0.03331, 0.0469455], radius: 0.067269}
    - {center: [0.0044219, 0.0678923, 0.0414648], radius: 0.068049}
    - {center: [-0.047963, 0.1713238, -0.0013021], radius: 0.050969}
    - {center: [0.0432578, 0.1698957, -0.0024174], radius: 0.051340}
    - {center: [-0.0004464, 0.1670183, -0.0459807], radius: 0.049062}
    - {center: [-0.0461818, 0.003577, 0.0068407], radius: 0.037194}
    - {center: [0.0555154, 0.0231078, 0.0009717], radius: 0.020707}
  lbr_iiwa_link_5:
    - {center: [0.0022702, 0.0499398, 0.0846909], radius: 0.071378}
    - {center: [-0.0278139, -0.0184182, 0.0404973], radius: 0.062923}
    - {center: [-0.0129377, 0.0144974, 0.0247843], radius: 0.060980}
    - {center: [0.0261537, 0.076446, 0.1904205], radius: 0.057276}
    - {center: [-0.0258055, 0.0777111, 0.1879201], radius: 0.057565}
    - {center: [0.0407652, -0.0118096, 0.0561571], radius: 0.049739}
    - {center: [0.0040328, -0.0608295, 0.0286901], radius: 0.042007}
    - {center: [0.0257591, 0.0294724, 0.0149764], radius: 0.047678}
    - {center: [-0.0013767, 0.0610472, 0.2414603], radius: 0.045394}
    - {center: [0.0437239, -0.0216319, 0.0143516], radius: 0.042328}
  lbr_iiwa_link_6:
    - {center: [-0.0016564, 0.0002604, -0.0312403], radius: 0.061789}
    - {center: [0.013953, 0.0319278, -0.0258914], radius: 0.068432}
    - {center: [-0.0493862, -0.0253998, -0.027818], radius: 0.012647}
    - {center: [0.0322633, -0.0242967, -0.0344003], radius: 0.026354}
    - {center: [0.0048822, -0.0131175, 0.0080092], radius: 0.070773}
    - {center: [-0.0050091, -0.0376319, 0.0042067], radius: 0.065616}
    - {center: [-0.0151532, 0.0282019, -0.009801], radius: 0.070311}
    - {center: [0.024454, -0.0521783, 0.0356049], radius: 0.025193}
    - {center: [-0.0071384, 0.0555712, 0.0316594], radius: 0.048152}
    - {center: [0.023468, 0.0612426, 0.0230022], radius: 0.040047}
  lbr_iiwa_link_7:
    - {center: [0.0271681, 0.0060752, 0.0250659], radius: 0.036433}
    - {center: [-0.0252506, -0.0065287, 0.0218303], radius: 0.035592}
    - {center: [-0.0098273, 0.0314481, 0.0191747], radius: 0.033390}
    - {center: [0.0054973, -0.0338385, 0.0184971], radius: 0.032660}
    - {center: [-0.0000725, -0.0002236, -0.0028349], radius: 0.026374}
    - {center: [0.040724, -0.0219064, 0.0025643], radius: 0.022590}
    - {center: [0.0183633, 0.0391199, 0.0134657], radius: 0.020816}
    - {center: [0.0368778, 0.0289282, 0.0027742], radius: 0.011463}
    - {center: [-0.0273397, -0.03495, 0.0015823], radius: 0.018543}
    - {center: [-0.0438969, 0.0204532, 0.0011004], radius: 0.019832}
# Pairs whose meshes provably never meet (benchmarks/never_pairs.py): least mesh
# distance on a 3-degree grid of the two joints between them > the bound.
#   lbr_iiwa_link_0 - lbr_iiwa_link_2: 46.5 mm > 16.6 mm
#   lbr_iiwa_link_1 - lbr_iiwa_link_3: 62.2 mm > 20.2 mm
#   lbr_iiwa_link_2 - lbr_iiwa_link_4: 85.0 mm > 15.9 mm
#   lbr_iiwa_link_3 - lbr_iiwa_link_5: 60.8 mm > 19.3 mm
#   lbr_iiwa_link_4 - lbr_iiwa_link_6: 128.8 mm > 10.7 mm
#   lbr_iiwa_link_5 - lbr_iiwa_link_7: 30.6 mm > 5.0 mm
self_collision_ignore:
  lbr_iiwa_link_0: [lbr_iiwa_link_2]
  lbr_iiwa_link_1: [lbr_iiwa_link_3]
  lbr_iiwa_link_2: [lbr_iiwa_link_4]
  lbr_iiwa_link_3: [lbr_iiwa_link_5]
  lbr_iiwa_link_4: [lbr_iiwa_link_6]
  lbr_iiwa_link_5: [lbr_iiwa_link_7]
