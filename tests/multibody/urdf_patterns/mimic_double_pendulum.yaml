name: mimic_double_pendulum
urdf: mimic_double_pendulum.urdf
actuated: [shoulder]
home: {shoulder: 0.3}
