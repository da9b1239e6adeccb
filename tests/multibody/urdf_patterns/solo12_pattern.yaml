name: solo12_pattern
urdf: solo12_pattern.urdf
floating_base: spatial
actuated: [FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE, HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE]
contacts:
  - {name: FL, link: FL_FOOT, point: [0, 0, 0]}
  - {name: FR, link: FR_FOOT, point: [0, 0, 0]}
  - {name: HL, link: HL_FOOT, point: [0, 0, 0]}
  - {name: HR, link: HR_FOOT, point: [0, 0, 0]}
