//! The search graph: loading, checking, generators, distances and DOT export.
//!
//! Graphs are undirected, connected and unit-cost (semantics.md, "World").
//! They come from the project's own YAML graph format (graphs/*.yaml, which
//! are also built into the binary), from an edge-list CSV, from inline
//! `nodes`/`edges`, or from a generator (`grid`, `line`). Underneath sits a
//! petgraph `UnGraph`; the engine reads flat neighbour arrays and an all-pairs
//! hop-distance table derived from it, because the simulator's inner loop must
//! not chase pointers.

use crate::label::Label;
use petgraph::graph::{NodeIndex, UnGraph};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt::Write as _;

/// Dense node index, `0..n`, in the order the graph lists its nodes.
pub type NodeId = usize;

/// A problem with a graph's definition.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// The graph has no node.
    #[error("the graph has no nodes")]
    Empty,
    /// A node label appears twice in `nodes`.
    #[error("node {0} is listed twice in `nodes`")]
    DuplicateNode(Label),
    /// An edge names a node that `nodes` does not list.
    #[error("edge [{0}, {1}] names node {2}, which is not in `nodes`")]
    UnknownEndpoint(Label, Label, Label),
    /// An edge from a node to itself.
    #[error(
        "edge [{0}, {0}] is a self-loop; staying is always allowed, so self-loops are not written"
    )]
    SelfLoop(Label),
    /// The same undirected edge twice.
    #[error("edge [{0}, {1}] appears twice (edges are undirected)")]
    DuplicateEdge(Label, Label),
    /// Not every node can reach every other.
    #[error("the graph is disconnected: node {unreachable} cannot be reached from node {from} ({components} components)")]
    Disconnected {
        /// A node of the first component.
        from: Label,
        /// A node outside it.
        unreachable: Label,
        /// How many components there are.
        components: usize,
    },
    /// The depot label is not a node.
    #[error("depot {0} is not a node of the graph")]
    UnknownDepot(Label),
    /// A generator was given zero or absurd sizes.
    #[error("{0}")]
    BadGenerator(String),
    /// The all-pairs hop-distance table would cost more than [`MAX_DISTANCE_WORK`].
    #[error("a graph of {nodes} nodes and {edges} edges is too large: its all-pairs hop distances take nodes x (nodes + 2 edges) = {work:.2e} steps, more than the engine's {MAX_DISTANCE_WORK:.0e} (and {nodes}^2 table entries); use a smaller or sparser graph")]
    TooLarge {
        /// Nodes.
        nodes: usize,
        /// Edges.
        edges: usize,
        /// `nodes * (nodes + 2 edges)`.
        work: f64,
    },
    /// A CSV edge list could not be read.
    #[error("line {line}: {message}")]
    Csv {
        /// 1-based line in the CSV file.
        line: usize,
        /// What was wrong.
        message: String,
    },
}

/// The largest graph the engine accepts (hop distances are stored as `u16`).
pub const MAX_NODES: usize = 20_000;

/// The most work the all-pairs hop-distance table may take, in BFS steps
/// (`nodes * (nodes + 2 edges)`): about a tenth of a second, so that any
/// experiment file is accepted or refused quickly (a 50 x 50 grid needs
/// 3e7, a 1 MB file of 4,000 nodes and 85,000 edges would need 7e8).
pub const MAX_DISTANCE_WORK: f64 = 1e8;

/// An undirected, connected, unit-cost graph with labelled nodes.
#[derive(Debug, Clone)]
pub struct Graph {
    name: String,
    source: Option<String>,
    description: Option<String>,
    labels: Vec<Label>,
    index: HashMap<Label, NodeId>,
    depot: Option<NodeId>,
    petgraph: UnGraph<(), ()>,
    /// `offsets[v]..offsets[v+1]` indexes `closed` for node v: its neighbours
    /// in edge order, then v itself last (the action order of the authors' code).
    offsets: Vec<u32>,
    closed: Vec<u32>,
    edges: Vec<(NodeId, NodeId)>,
    dist: Vec<u16>,
}

impl Graph {
    /// Builds and checks a graph from labels and label pairs.
    ///
    /// Neighbour order is the order in which edges are listed.
    pub fn new(
        name: impl Into<String>,
        nodes: Vec<Label>,
        edges: &[(Label, Label)],
        depot: Option<Label>,
    ) -> Result<Self, GraphError> {
        if nodes.is_empty() {
            return Err(GraphError::Empty);
        }
        if nodes.len() > MAX_NODES {
            return Err(GraphError::BadGenerator(format!(
                "{} nodes is more than the {MAX_NODES} the engine supports",
                nodes.len()
            )));
        }
        let mut index = HashMap::with_capacity(nodes.len());
        for (i, l) in nodes.iter().enumerate() {
            if index.insert(l.clone(), i).is_some() {
                return Err(GraphError::DuplicateNode(l.clone()));
            }
        }
        let n = nodes.len();
        let mut petgraph = UnGraph::<(), ()>::with_capacity(n, edges.len());
        for _ in 0..n {
            petgraph.add_node(());
        }
        let mut seen = std::collections::HashSet::with_capacity(edges.len());
        let mut pairs = Vec::with_capacity(edges.len());
        for (a, b) in edges {
            let lookup = |l: &Label| {
                index
                    .get(l)
                    .copied()
                    .ok_or_else(|| GraphError::UnknownEndpoint(a.clone(), b.clone(), l.clone()))
            };
            let (u, v) = (lookup(a)?, lookup(b)?);
            if u == v {
                return Err(GraphError::SelfLoop(a.clone()));
            }
            if !seen.insert((u.min(v), u.max(v))) {
                return Err(GraphError::DuplicateEdge(a.clone(), b.clone()));
            }
            petgraph.add_edge(NodeIndex::new(u), NodeIndex::new(v), ());
            pairs.push((u, v));
        }
        let depot = match depot {
            None => None,
            Some(l) => Some(*index.get(&l).ok_or(GraphError::UnknownDepot(l))?),
        };
        let work = n as f64 * (n as f64 + 2.0 * pairs.len() as f64);
        if work > MAX_DISTANCE_WORK {
            return Err(GraphError::TooLarge {
                nodes: n,
                edges: pairs.len(),
                work,
            });
        }
        let components = petgraph::algo::connected_components(&petgraph);
        let mut g = Graph {
            name: name.into(),
            source: None,
            description: None,
            labels: nodes,
            index,
            depot,
            petgraph,
            offsets: Vec::new(),
            closed: Vec::new(),
            edges: pairs,
            dist: Vec::new(),
        };
        g.build_neighbourhoods();
        g.build_distances();
        if components > 1 {
            let far = (0..n)
                .find(|&v| g.dist[v] == u16::MAX)
                .expect("a disconnected graph has an unreachable node");
            return Err(GraphError::Disconnected {
                from: g.labels[0].clone(),
                unreachable: g.labels[far].clone(),
                components,
            });
        }
        Ok(g)
    }

    fn build_neighbourhoods(&mut self) {
        let n = self.labels.len();
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n];
        for &(u, v) in &self.edges {
            lists[u].push(v as u32);
            lists[v].push(u as u32);
        }
        self.offsets = Vec::with_capacity(n + 1);
        self.closed = Vec::with_capacity(2 * self.edges.len() + n);
        self.offsets.push(0);
        for (v, list) in lists.into_iter().enumerate() {
            self.closed.extend(list);
            self.closed.push(v as u32);
            self.offsets.push(self.closed.len() as u32);
        }
    }

    /// All-pairs hop distances by one BFS per node over the neighbourhood
    /// lists (`u16::MAX` = unreachable).
    fn build_distances(&mut self) {
        let n = self.labels.len();
        self.dist = vec![u16::MAX; n * n];
        let mut queue: Vec<u32> = Vec::with_capacity(n);
        for s in 0..n {
            let row = &mut self.dist[s * n..(s + 1) * n];
            row[s] = 0;
            queue.clear();
            queue.push(s as u32);
            let mut head = 0;
            while head < queue.len() {
                let u = queue[head] as usize;
                head += 1;
                let du = row[u];
                let (a, b) = (self.offsets[u] as usize, self.offsets[u + 1] as usize);
                for &w in &self.closed[a..b] {
                    if row[w as usize] == u16::MAX {
                        row[w as usize] = du + 1;
                        queue.push(w);
                    }
                }
            }
        }
    }

    /// Sets the provenance note carried into `rmures graph` and the docs.
    pub fn with_source(mut self, source: Option<String>, description: Option<String>) -> Self {
        self.source = source;
        self.description = description;
        self
    }

    /// The graph's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Where the topology comes from, if known.
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }
    /// A one-line description, if any.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }
    /// Number of nodes `n`.
    pub fn num_nodes(&self) -> usize {
        self.labels.len()
    }
    /// Number of undirected edges `m`.
    pub fn num_edges(&self) -> usize {
        self.edges.len()
    }
    /// The edges as index pairs, in file order.
    pub fn edges(&self) -> &[(NodeId, NodeId)] {
        &self.edges
    }
    /// The default start node, if the graph names one.
    pub fn depot(&self) -> Option<NodeId> {
        self.depot
    }
    /// The label of node `v`.
    pub fn label(&self, v: NodeId) -> &Label {
        &self.labels[v]
    }
    /// All labels, by index.
    pub fn labels(&self) -> &[Label] {
        &self.labels
    }
    /// The index of a label.
    pub fn node(&self, label: &Label) -> Option<NodeId> {
        self.index.get(label).copied()
    }
    /// The closed neighbourhood `N[v]`: neighbours in edge order, then `v` itself.
    #[inline]
    pub fn closed_neighbourhood(&self, v: NodeId) -> &[u32] {
        &self.closed[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }
    /// The open neighbourhood `N(v)`.
    #[inline]
    pub fn neighbours(&self, v: NodeId) -> &[u32] {
        let c = self.closed_neighbourhood(v);
        &c[..c.len() - 1]
    }
    /// Degree of `v`.
    pub fn degree(&self, v: NodeId) -> usize {
        self.neighbours(v).len()
    }
    /// Largest degree (MUSEUM: 8).
    pub fn max_degree(&self) -> usize {
        (0..self.num_nodes())
            .map(|v| self.degree(v))
            .max()
            .unwrap_or(0)
    }
    /// True if `u` and `v` are equal or adjacent: a legal single move.
    #[inline]
    pub fn is_move(&self, u: NodeId, v: NodeId) -> bool {
        self.distance(u, v) <= 1
    }
    /// Hop distance between two nodes.
    #[inline]
    pub fn distance(&self, u: NodeId, v: NodeId) -> u16 {
        self.dist[u * self.labels.len() + v]
    }
    /// Row `u` of the hop-distance table.
    #[inline]
    pub fn distances_from(&self, u: NodeId) -> &[u16] {
        let n = self.labels.len();
        &self.dist[u * n..(u + 1) * n]
    }
    /// The largest hop distance between two nodes.
    pub fn diameter(&self) -> u16 {
        self.dist.iter().copied().max().unwrap_or(0)
    }
    /// The underlying petgraph graph (node `i` is `NodeIndex::new(i)`).
    pub fn petgraph(&self) -> &UnGraph<(), ()> {
        &self.petgraph
    }

    /// A Graphviz DOT rendering (labels quoted; the depot drawn as a box).
    pub fn to_dot(&self) -> String {
        let mut s = format!("graph \"{}\" {{\n", escape(&self.name));
        for (v, l) in self.labels.iter().enumerate() {
            let shape = if Some(v) == self.depot {
                " [shape=box]"
            } else {
                ""
            };
            let _ = writeln!(s, "  \"{}\"{shape};", escape(l.as_str()));
        }
        for &(u, v) in &self.edges {
            let _ = writeln!(
                s,
                "  \"{}\" -- \"{}\";",
                escape(self.labels[u].as_str()),
                escape(self.labels[v].as_str())
            );
        }
        s.push_str("}\n");
        s
    }

    /// A short human-readable description: sizes, degrees, diameter, source.
    pub fn describe(&self) -> String {
        let n = self.num_nodes();
        let mut s = String::new();
        let _ = writeln!(s, "graph:     {}", self.name);
        if let Some(d) = &self.description {
            let _ = writeln!(s, "about:     {d}");
        }
        if let Some(src) = &self.source {
            let _ = writeln!(s, "source:    {src}");
        }
        let _ = writeln!(s, "nodes:     {n}");
        let _ = writeln!(s, "edges:     {}", self.num_edges());
        let min_deg = (0..n).map(|v| self.degree(v)).min().unwrap_or(0);
        let _ = writeln!(
            s,
            "degree:    min {min_deg}, max {}, mean {:.2}",
            self.max_degree(),
            2.0 * self.num_edges() as f64 / n as f64
        );
        let _ = writeln!(s, "diameter:  {}", self.diameter());
        match self.depot {
            Some(d) => {
                let _ = writeln!(
                    s,
                    "depot:     {} (degree {})",
                    self.labels[d],
                    self.degree(d)
                );
            }
            None => {
                let _ = writeln!(s, "depot:     none (give robots.start)");
            }
        }
        let _ = writeln!(s, "t_max 2n:  {}", 2 * n);
        s
    }

    /// The graph in the project's YAML graph format.
    pub fn to_file(&self) -> GraphFile {
        GraphFile {
            name: Some(self.name.clone()),
            description: self.description.clone(),
            source: self.source.clone(),
            depot: self.depot.map(|d| self.labels[d].clone()),
            nodes: Some(self.labels.clone()),
            edges: self
                .edges
                .iter()
                .map(|&(u, v)| [self.labels[u].clone(), self.labels[v].clone()])
                .collect(),
        }
    }
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

/// The project's graph format (graphs/*.yaml, and inline `graph:` maps).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GraphFile {
    /// A short name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// One line on what the graph is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Where the topology comes from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The default start node of the robots.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depot: Option<Label>,
    /// Node labels, in index order; if absent, nodes are taken from the edges
    /// in order of first appearance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<Label>>,
    /// Undirected edges as label pairs.
    pub edges: Vec<[Label; 2]>,
}

impl GraphFile {
    /// Checks the file and builds the graph, named `fallback_name` if it has no name.
    pub fn build(&self, fallback_name: &str) -> Result<Graph, GraphError> {
        let pairs: Vec<(Label, Label)> = self
            .edges
            .iter()
            .map(|[a, b]| (a.clone(), b.clone()))
            .collect();
        let nodes = match &self.nodes {
            Some(n) => n.clone(),
            None => nodes_from_edges(&pairs),
        };
        let name = self
            .name
            .clone()
            .unwrap_or_else(|| fallback_name.to_string());
        Ok(Graph::new(name, nodes, &pairs, self.depot.clone())?
            .with_source(self.source.clone(), self.description.clone()))
    }
}

fn nodes_from_edges(pairs: &[(Label, Label)]) -> Vec<Label> {
    let mut seen = std::collections::HashSet::new();
    let mut nodes = Vec::new();
    for (a, b) in pairs {
        for l in [a, b] {
            if seen.insert(l.clone()) {
                nodes.push(l.clone());
            }
        }
    }
    nodes
}

/// Parses an edge-list CSV (`u,v` per line, an optional header, `#` comments).
///
/// An edge listed in both directions (as the MUSEUM/OFFICE lists of
/// Hollinger et al. are) is one undirected edge; the same row twice is an
/// error. Nodes are numbered in order of first appearance.
pub fn parse_edge_csv(name: &str, text: &str, depot: Option<Label>) -> Result<Graph, GraphError> {
    let mut rows: Vec<(usize, Label, Label, String)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 2 || fields.iter().any(|f| f.is_empty()) {
            return Err(GraphError::Csv {
                line: i + 1,
                message: format!("expected two comma-separated node labels, found `{line}`"),
            });
        }
        rows.push((
            i + 1,
            Label::text(fields[0]),
            Label::text(fields[1]),
            line.to_string(),
        ));
    }
    // A header row (`Room,Connected_Room`) names nothing that any edge uses.
    if rows.len() > 1 {
        let (_, a, b, _) = &rows[0];
        let used = |l: &Label| rows[1..].iter().any(|(_, x, y, _)| x == l || y == l);
        if !used(a) && !used(b) {
            rows.remove(0);
        }
    }
    let mut directed = std::collections::HashSet::new();
    let mut undirected = std::collections::HashSet::new();
    let mut pairs: Vec<(Label, Label)> = Vec::new();
    for (line, a, b, text) in rows {
        if a == b {
            return Err(GraphError::SelfLoop(a));
        }
        if !directed.insert((a.clone(), b.clone())) {
            return Err(GraphError::Csv {
                line,
                message: format!("row `{text}` appears twice"),
            });
        }
        let key = if a <= b {
            (a.clone(), b.clone())
        } else {
            (b.clone(), a.clone())
        };
        if undirected.insert(key) {
            pairs.push((a, b));
        }
    }
    if pairs.is_empty() {
        return Err(GraphError::Csv {
            line: 1,
            message: "no edges found".into(),
        });
    }
    let nodes = nodes_from_edges(&pairs);
    Graph::new(name, nodes, &pairs, depot)
}

/// A `width x height` 4-connected grid; node `(x, y)` is labelled `y * width + x + 1`.
pub fn grid(width: usize, height: usize) -> Result<Graph, GraphError> {
    if width == 0 || height == 0 || width * height < 2 || width * height > MAX_NODES {
        return Err(GraphError::BadGenerator(format!(
            "grid {width}x{height}: width and height must be at least 1, with 2..={MAX_NODES} nodes in all"
        )));
    }
    let id = |x: usize, y: usize| Label::int((y * width + x + 1) as i64);
    let nodes: Vec<Label> = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| id(x, y))
        .collect();
    let mut edges = Vec::new();
    for y in 0..height {
        for x in 0..width {
            if x + 1 < width {
                edges.push((id(x, y), id(x + 1, y)));
            }
            if y + 1 < height {
                edges.push((id(x, y), id(x, y + 1)));
            }
        }
    }
    Ok(Graph::new(
        format!("grid{width}x{height}"),
        nodes,
        &edges,
        Some(id(0, 0)),
    )?
    .with_source(None, Some(format!("{width}x{height} grid, 4-connected"))))
}

/// A path graph `1 - 2 - ... - length`.
pub fn line(length: usize) -> Result<Graph, GraphError> {
    if !(2..=MAX_NODES).contains(&length) {
        return Err(GraphError::BadGenerator(format!(
            "line of {length} nodes: length must be in 2..={MAX_NODES}"
        )));
    }
    let nodes: Vec<Label> = (1..=length as i64).map(Label::int).collect();
    let edges: Vec<(Label, Label)> = nodes
        .windows(2)
        .map(|w| (w[0].clone(), w[1].clone()))
        .collect();
    Ok(
        Graph::new(format!("line{length}"), nodes, &edges, Some(Label::int(1)))?
            .with_source(None, Some(format!("path graph of {length} nodes"))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l(v: i64) -> Label {
        Label::int(v)
    }

    #[test]
    fn neighbourhood_lists_neighbours_in_edge_order_then_self() {
        let g = Graph::new(
            "t",
            vec![l(1), l(2), l(3)],
            &[(l(1), l(3)), (l(1), l(2))],
            None,
        )
        .unwrap();
        assert_eq!(g.closed_neighbourhood(0), &[2, 1, 0]);
        assert_eq!(g.neighbours(1), &[0]);
        assert_eq!(g.distance(1, 2), 2);
        assert!(g.is_move(0, 0) && g.is_move(0, 1) && !g.is_move(1, 2));
    }

    #[test]
    fn rejects_self_loops_duplicates_and_disconnection() {
        let nodes = vec![l(1), l(2), l(3)];
        assert!(matches!(
            Graph::new("t", nodes.clone(), &[(l(1), l(1))], None),
            Err(GraphError::SelfLoop(_))
        ));
        assert!(matches!(
            Graph::new("t", nodes.clone(), &[(l(1), l(2)), (l(2), l(1))], None),
            Err(GraphError::DuplicateEdge(..))
        ));
        assert!(matches!(
            Graph::new("t", nodes.clone(), &[(l(1), l(2))], None),
            Err(GraphError::Disconnected { .. })
        ));
        assert!(matches!(
            Graph::new("t", nodes, &[(l(1), l(4))], None),
            Err(GraphError::UnknownEndpoint(..))
        ));
    }

    #[test]
    fn grid_has_the_right_shape() {
        let g = grid(10, 10).unwrap();
        assert_eq!(g.num_nodes(), 100);
        assert_eq!(g.num_edges(), 180);
        assert_eq!(g.diameter(), 18);
        assert!(grid(0, 3).is_err());
    }

    #[test]
    fn csv_merges_both_directions_and_skips_the_header() {
        let g = parse_edge_csv("c", "Room,Connected\n1,2\n2,1\n2,3\n", None).unwrap();
        assert_eq!(g.num_edges(), 2);
        let e = parse_edge_csv("c", "1,2\n1,2\n", None).unwrap_err();
        assert!(matches!(e, GraphError::Csv { line: 2, .. }), "{e}");
        assert!(parse_edge_csv("c", "1;2\n", None).is_err());
    }

    #[test]
    fn dot_quotes_labels() {
        let g = Graph::new(
            "t",
            vec![Label::text("a b"), l(2)],
            &[(Label::text("a b"), l(2))],
            None,
        )
        .unwrap();
        assert!(g.to_dot().contains("\"a b\" -- \"2\";"));
    }
}
