"""The KPIECE family: KPIECE1, BKPIECE1, LBKPIECE1, on a projection grid."""
