# Scenario 1 of Sec. VII-A: the keyframe selection rules of Example 3 (varpi = varpi_1 & varpi_2 & varpi_3).
# keyframe: (heading change, step length, apex velocity, apex height z(t_k+1), switch height z(zeta_k)),
# each s/m/h (small/medium/high value of the environment's keyframe_values) or * (optimised).
name: scn1
description: "Example 3"
rules:
  - name: varpi_1
    comment: "approaching or on stairs: large step, small apex velocity, high apex and switch heights"
    when: "st"
    keyframe: ["*", "h", "s", "h", "h"]
  - name: varpi_2
    comment: "ground level: medium step, high apex velocity, medium heights"
    when: "gd & !st"
    keyframe: ["*", "m", "h", "m", "m"]
  - name: varpi_3
    comment: "lower or upper level: small step, medium apex velocity, medium heights"
    when: "(ul | ll) & !st"
    keyframe: ["*", "s", "m", "m", "m"]
