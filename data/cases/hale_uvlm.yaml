# The HALE wing with the UVLM and geometrically nonlinear aerodynamics at LCO amplitudes: cubic
# structural ROM (as data/cases/hale.yaml) + a normalwash ARX trained on UVLM records of several
# amplitudes (aero_sysid/normalwash_arx.hpp: the panels' exact normalwash as input map, an ARX for
# the wake dynamics), ROM-ROM flutter and an LCO sweep above it. The same pairing, on a 6 x 12
# lattice, is within 0.33 % of direct UVLM coupling in LCO amplitude (docs/coupling.md, "Nonlinear
# HALE + UVLM"). Run:  aerorom run data/cases/hale_uvlm.yaml   (schema: docs/case_file.md)
name: hale_uvlm
description: Patil-Hodges-Cesnik HALE wing, cubic structural ROM + UVLM normalwash ARX, ROM-ROM flutter and LCO
output: out/hale_uvlm
structure:
  model: ../models/hale.yaml
  modes: 3            # flap 1, flap 2, torsion 1 (no in-plane mode: the normalwash is the UVLM's whole nonlinearity)
  rom:
    method: mcewan
    modes: [1, 2, 3]
    fit:
      r2: 0.9999
      order: 3
      coupling: 2
aero:
  flow: ../flow/hale_uvlm.yaml   # 6 x 24 panels, 30-chord prescribed wake, fixed surface
  training:           # band-limited random records (all modes, up to 2 w_F), from the linear range to the LCO's q ~ 1
    - {signal: random, args: ["--amplitude", "0.01,0.005,0.01", "--frequencies", "49", "--duration", "12", "--seed", "12"]}
    - {signal: random, args: ["--amplitude", "0.15,0.075,0.15", "--frequencies", "49", "--duration", "12", "--seed", "8"]}
    - {signal: random, args: ["--amplitude", "0.3,0.15,0.3", "--frequencies", "49", "--duration", "12", "--seed", "9"]}
    - {signal: random, args: ["--amplitude", "0.45,0.225,0.45", "--frequencies", "49", "--duration", "12", "--seed", "10"]}
    - {signal: random, args: ["--amplitude", "0.6,0.3,0.6", "--frequencies", "49", "--duration", "12", "--seed", "11"]}
  validation:         # unseen by the training
    signal: random
    args: ["--amplitude", "0.4,0.2,0.4", "--frequencies", "49", "--duration", "12", "--seed", "99"]
  rom:
    model: normalwash_arx
    orders: [11, 12]
    args: ["--ridge", "1e-10"]
flutter:
  speeds: "22:40:0.5"
  direct: true        # also p-k on the UVLM's own Q(ik)
lco:
  speeds: "30:36:0.5"
  sweep: both
  duration: 40
  histories: [31, 33, 35]
plots: true
