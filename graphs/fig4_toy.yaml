# The one-step toy of the R-FAC paper's Fig. 1 and Fig. 4 (Guo et al., IEEE T-RO):
# two robots at the depot, two rooms A and B next to it. With the target at A
# w.p. 0.8 and at B w.p. 0.2 and every move failing w.p. rho, sending one robot
# to each room captures w.p. 1 - rho and sending both to A w.p. 0.8 (1 - rho^2):
# dispersing is optimal exactly when rho < 0.25.
name: fig4_toy
description: "Paper Fig. 1/4 toy: depot D with rooms A and B, one step"
source: "Guo et al., R-FAC, IEEE T-RO, Fig. 1 and Fig. 4"
depot: D
nodes: [D, A, B]
edges: [[D, A], [D, B]]
