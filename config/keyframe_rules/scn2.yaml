# Scenario 2 of Sec. VII-A: Example 3 with the step length l_k left free (*) to be optimised.
# keyframe: (heading change, step length, apex velocity, apex height z(t_k+1), switch height z(zeta_k)),
# each s/m/h (small/medium/high value of the environment's keyframe_values) or * (optimised).
name: scn2
description: "Example 3 with the step length left free"
rules:
  - name: varpi_1
    comment: "approaching or on stairs: large step, small apex velocity, high apex and switch heights"
    when: "st"
    keyframe: ["*", "*", "s", "h", "h"]
  - name: varpi_2
    comment: "ground level: medium step, high apex velocity, medium heights"
    when: "gd & !st"
    keyframe: ["*", "*", "h", "m", "m"]
  - name: varpi_3
    comment: "lower or upper level: small step, medium apex velocity, medium heights"
    when: "(ul | ll) & !st"
    keyframe: ["*", "*", "m", "m", "m"]
