dq_max: ["a\nb"]
