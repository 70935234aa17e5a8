gains:
  K_qp: [1, 2]
