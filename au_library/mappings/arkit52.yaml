# Apple ARKit's 52 face blendshapes as FACS AU intensities (full shape = these AUs at these intensities).
# Written by the glTF helper for the export's `names=arkit` option (issue 12); the input-tables helper
# (issue 13) owns this table and may replace it with the same schema. L/R prefixes are the face's own
# left and right (ARKit's "Left" is the user's left, as seen by the face itself).
# Eye turns are both eyes in facs-engine (one channel: the mean of the two sides), so eyeLook*Left
# with eyeLook*Right at the same weight gives the whole AU.
schema_version: 1
mapping:
  browDownLeft: {L4: 1.0}
  browDownRight: {R4: 1.0}
  browInnerUp: {AU1: 1.0}
  browOuterUpLeft: {L2: 1.0}
  browOuterUpRight: {R2: 1.0}
  cheekSquintLeft: {L6: 1.0}
  cheekSquintRight: {R6: 1.0}
  eyeBlinkLeft: {L43: 1.0}
  eyeBlinkRight: {R43: 1.0}
  eyeLookDownLeft: {L64: 1.0}
  eyeLookDownRight: {R64: 1.0}
  eyeLookInLeft: {L62: 1.0}
  eyeLookInRight: {R61: 1.0}
  eyeLookOutLeft: {L61: 1.0}
  eyeLookOutRight: {R62: 1.0}
  eyeLookUpLeft: {L63: 1.0}
  eyeLookUpRight: {R63: 1.0}
  eyeSquintLeft: {L7: 1.0}
  eyeSquintRight: {R7: 1.0}
  eyeWideLeft: {L5: 1.0}
  eyeWideRight: {R5: 1.0}
  jawOpen: {AU26: 1.0}
  mouthDimpleLeft: {L14: 1.0}
  mouthDimpleRight: {R14: 1.0}
  mouthFrownLeft: {L15: 1.0}
  mouthFrownRight: {R15: 1.0}
  mouthFunnel: {AU22: 1.0}
  mouthLowerDownLeft: {L16: 1.0}
  mouthLowerDownRight: {R16: 1.0}
  mouthPressLeft: {L24: 1.0}
  mouthPressRight: {R24: 1.0}
  mouthPucker: {AU18: 1.0}
  mouthRollLower: {AU28: 1.0}   # the library's AU28 sucks both lips; upper and lower share it
  mouthRollUpper: {AU28: 1.0}
  mouthShrugLower: {AU17: 1.0}
  mouthSmileLeft: {L12: 1.0}
  mouthSmileRight: {R12: 1.0}
  mouthStretchLeft: {L20: 1.0}
  mouthStretchRight: {R20: 1.0}
  mouthUpperUpLeft: {L10: 1.0}
  mouthUpperUpRight: {R10: 1.0}
  noseSneerLeft: {L9: 1.0}
  noseSneerRight: {R9: 1.0}
unmapped:
  cheekPuff: "AU34 (puff) is not in the library: the face has no cheek inflation"
  jawForward: "AU29 (jaw thrust) is not in the library: the jaw only opens about its axis"
  jawLeft: "AU30 (jaw sideways) is not in the library"
  jawRight: "AU30 (jaw sideways) is not in the library"
  mouthClose: "a corrective shape (lips closed while the jaw is open), not an AU"
  mouthLeft: "the whole mouth moved sideways has no AU"
  mouthRight: "the whole mouth moved sideways has no AU"
  mouthShrugUpper: "the upper lip pushed up by AU17's chin boss; no AU of its own"
  tongueOut: "AU19 (tongue show): the head has no tongue"
