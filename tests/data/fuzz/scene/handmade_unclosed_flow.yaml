object: [1, 2
  mass_kg: {