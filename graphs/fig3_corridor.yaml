# The corridor toy of the R-FAC paper's Fig. 3 (Guo et al., IEEE T-RO): two
# robots leave the depot, pass room A and reach the target's room G. Each
# robot fails w.p. 0.3 on the way to A. It contrasts the TD error of VDN's sum
# with V2DN's log-sum-exp when the team shrinks.
name: fig3_corridor
description: "Paper Fig. 3 toy: depot D -> room A -> target room G"
source: "Guo et al., R-FAC, IEEE T-RO, Fig. 3"
depot: D
nodes: [D, A, G]
edges: [[D, A], [A, G]]
