# expect: 15:790: error: the instances expand to more than 50000 nodes (in instance a2 ( | hint: each instance copies its template's body; use fewer or smaller
# instances multiplying a body beyond the expansion limit
redcube: 1
name: bomb
templates:
  leaf:
    subsystem:
      kind: control
      period_ms: 1
      rows: &row [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
      table: [*row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row, *row]
      behaviours: {B: {initial: true, terminal: true}}
  wide:
    agent:
      subsystems: {s0: {instance_of: leaf}, s1: {instance_of: leaf}, s2: {instance_of: leaf}, s3: {instance_of: leaf}, s4: {instance_of: leaf}, s5: {instance_of: leaf}, s6: {instance_of: leaf}, s7: {instance_of: leaf}, s8: {instance_of: leaf}, s9: {instance_of: leaf}, s10: {instance_of: leaf}, s11: {instance_of: leaf}, s12: {instance_of: leaf}, s13: {instance_of: leaf}, s14: {instance_of: leaf}, s15: {instance_of: leaf}, s16: {instance_of: leaf}, s17: {instance_of: leaf}, s18: {instance_of: leaf}, s19: {instance_of: leaf}, s20: {instance_of: leaf}, s21: {instance_of: leaf}, s22: {instance_of: leaf}, s23: {instance_of: leaf}, s24: {instance_of: leaf}, s25: {instance_of: leaf}, s26: {instance_of: leaf}, s27: {instance_of: leaf}, s28: {instance_of: leaf}, s29: {instance_of: leaf}, s30: {instance_of: leaf}, s31: {instance_of: leaf}, s32: {instance_of: leaf}, s33: {instance_of: leaf}, s34: {instance_of: leaf}, s35: {instance_of: leaf}, s36: {instance_of: leaf}, s37: {instance_of: leaf}, s38: {instance_of: leaf}, s39: {instance_of: leaf}}
agents:
  a0: {instance_of: wide}
  a1: {instance_of: wide}
  a2: {instance_of: wide}
  a3: {instance_of: wide}
  a4: {instance_of: wide}
  a5: {instance_of: wide}
  a6: {instance_of: wide}
  a7: {instance_of: wide}
  a8: {instance_of: wide}
  a9: {instance_of: wide}
  a10: {instance_of: wide}
  a11: {instance_of: wide}
