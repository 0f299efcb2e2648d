"""GR(1) specifications: variables, formulas, GR1Spec, gr1c reader, the WBL spec builder."""
