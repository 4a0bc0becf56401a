# ARKit's 52 face blendshapes (ARFaceAnchor.BlendShapeLocation; Live Link Face and web face trackers
# emit the same names) -> this library's AUs, with weights: a shape at value v adds v * weight to each AU
# (summed over shapes, then clipped to 1).
#
# Sides: ARKit's face coordinates have +x toward "the face's own left" (Apple, ARFaceAnchor), like
# CONVENTIONS.md, and a ...Left shape moves the subject's left side: ...Left -> L, ...Right -> R.
# Eye rotations (AU61-64) have no side in the rig (the mean of both sides is used), so each eye's look
# shape drives the one-sided AU: both eyes looking down (eyeLookDownLeft + eyeLookDownRight = 1 + 1) make
# a full AU64. An eye looking "in" (toward the nose) turns toward the other side of the face.
schema_version: 1
mapping:
  # brows
  browDownLeft: {L4: 1.0}
  browDownRight: {R4: 1.0}
  browInnerUp: {AU1: 1.0}
  browOuterUpLeft: {L2: 1.0}
  browOuterUpRight: {R2: 1.0}
  # lids
  eyeBlinkLeft: {L45: 1.0}
  eyeBlinkRight: {R45: 1.0}
  eyeSquintLeft: {L7: 1.0}
  eyeSquintRight: {R7: 1.0}
  eyeWideLeft: {L5: 1.0}
  eyeWideRight: {R5: 1.0}
  # gaze (AU61 toward the subject's left, AU62 right, AU63 up, AU64 down)
  eyeLookUpLeft: {L63: 1.0}
  eyeLookUpRight: {R63: 1.0}
  eyeLookDownLeft: {L64: 1.0}
  eyeLookDownRight: {R64: 1.0}
  eyeLookOutLeft: {L61: 1.0}     # the left eye looks out: toward the subject's left
  eyeLookInLeft: {L62: 1.0}      # the left eye looks toward the nose: the subject's right
  eyeLookOutRight: {R62: 1.0}
  eyeLookInRight: {R61: 1.0}
  # cheeks and nose
  cheekSquintLeft: {L6: 1.0}
  cheekSquintRight: {R6: 1.0}
  noseSneerLeft: {L9: 1.0}
  noseSneerRight: {R9: 1.0}
  # jaw
  jawOpen: {AU26: 1.0}
  # mouth
  mouthFunnel: {AU22: 1.0}
  mouthPucker: {AU18: 1.0}
  mouthSmileLeft: {L12: 1.0}
  mouthSmileRight: {R12: 1.0}
  mouthFrownLeft: {L15: 1.0}
  mouthFrownRight: {R15: 1.0}
  mouthDimpleLeft: {L14: 1.0}
  mouthDimpleRight: {R14: 1.0}
  mouthStretchLeft: {L20: 1.0}
  mouthStretchRight: {R20: 1.0}
  mouthPressLeft: {L24: 1.0}
  mouthPressRight: {R24: 1.0}
  mouthLowerDownLeft: {L16: 1.0}
  mouthLowerDownRight: {R16: 1.0}
  mouthUpperUpLeft: {L10: 1.0}
  mouthUpperUpRight: {R10: 1.0}
  mouthRollLower: {AU28: 0.5}    # AU28 sucks in both lips: each roll shape is half of it
  mouthRollUpper: {AU28: 0.5}
  mouthShrugLower: {AU17: 1.0}   # the chin boss pushes the lower lip up
unmapped:
  tongueOut: "the tongue (FACS AD19) is not modelled: the face has no tongue"
  cheekPuff: "cheeks blown out with air (FACS AD34) is not in this library"
  jawForward: "jaw thrust (FACS AU29) is not in this library"
  jawLeft: "jaw sideways (FACS AU30) is not in this library"
  jawRight: "jaw sideways (FACS AU30) is not in this library"
  mouthLeft: "the whole mouth shifted sideways has no FACS AU"
  mouthRight: "the whole mouth shifted sideways has no FACS AU"
  mouthClose: "lips kept together over an open jaw (a corrective for jawOpen), not an AU of its own"
  mouthShrugUpper: "the upper lip pushed up by a chin raise; no AU of its own (AU10 is a different, levator shape)"
