//! Resolving `graph:` to a [`Graph`]: built-in names, files, inline maps, generators.
//!
//! The graphs of graphs/ are compiled into the binary, so `graph: museum`
//! works from any directory. Relative paths are looked up beside the
//! experiment file first, then in the working directory.

use super::error::Problem;
use super::locate::line_of;
use super::schema::{GraphMap, GraphSpec};
use crate::graph::{self, Graph, GraphFile};
use crate::label::Label;
use std::path::{Path, PathBuf};

/// The built-in graphs: name and YAML text.
pub const BUILTIN: &[(&str, &str)] = &[
    ("museum", include_str!("../../graphs/museum.yaml")),
    ("office", include_str!("../../graphs/office.yaml")),
    ("fig4_toy", include_str!("../../graphs/fig4_toy.yaml")),
    (
        "fig3_corridor",
        include_str!("../../graphs/fig3_corridor.yaml"),
    ),
];

/// The names of the built-in graphs.
pub fn builtin_names() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = BUILTIN.iter().map(|(n, _)| *n).collect();
    v.push("grid10x10");
    v
}

/// Where relative paths are looked up.
#[derive(Debug, Clone)]
pub struct GraphContext {
    /// The experiment file as the user named it (for messages).
    pub file: String,
    /// Its text (to locate `graph:` for inline graphs).
    pub text: String,
    /// Its directory.
    pub dir: PathBuf,
}

fn find_path(ctx: &GraphContext, p: &str) -> PathBuf {
    let beside = ctx.dir.join(p);
    if Path::new(p).is_absolute() || beside.exists() {
        beside
    } else {
        PathBuf::from(p)
    }
}

/// Rewrites relative graph paths in `spec` as absolute ones, so a resolved
/// config written elsewhere still finds its graph.
pub fn absolutize(spec: &mut GraphSpec, ctx: &GraphContext) {
    let fix = |p: &mut String| {
        if let Ok(abs) = find_path(ctx, p).canonicalize() {
            *p = abs.display().to_string();
        }
    };
    match spec {
        GraphSpec::Name(n) if !BUILTIN.iter().any(|(b, _)| b == n) => fix(n),
        GraphSpec::Name(_) => {}
        GraphSpec::Map(m) => {
            if let Some(f) = m.file.as_mut() {
                fix(f);
            }
            if let Some(f) = m.csv.as_mut() {
                fix(f);
            }
        }
    }
}

/// Loads a graph YAML file (also used for the built-ins, with `name` as the file).
pub fn parse_graph_yaml(file: &str, text: &str, fallback: &str) -> Result<Graph, Problem> {
    super::check_depth(file, text)?;
    let gf: GraphFile = serde_yaml::from_str(text).map_err(|e| Problem::from_yaml(file, &e))?;
    gf.build(fallback)
        .map_err(|e| Problem::new(file, e.to_string()))
}

fn read_text(file: &Path, shown: &str) -> Result<String, Problem> {
    super::read_text_file(file).map_err(|m| Problem::new(shown, m))
}

fn load_path(
    ctx: &GraphContext,
    p: &str,
    depot: Option<Label>,
    csv: bool,
) -> Result<Graph, Problem> {
    let path = find_path(ctx, p);
    let shown = path.display().to_string();
    let text = read_text(&path, &shown)?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("graph")
        .to_string();
    let g = if csv {
        graph::parse_edge_csv(&stem, &text, depot.clone())
            .map_err(|e| Problem::new(&shown, e.to_string()))?
    } else {
        parse_graph_yaml(&shown, &text, &stem)?
    };
    if csv {
        return Ok(g);
    }
    with_depot(g, depot, &shown)
}

fn with_depot(g: Graph, depot: Option<Label>, shown: &str) -> Result<Graph, Problem> {
    match depot {
        None => Ok(g),
        Some(d) => {
            let f = g.to_file();
            GraphFile {
                depot: Some(d),
                ..f
            }
            .build(g.name())
            .map(|g2| {
                g2.with_source(
                    g.source().map(String::from),
                    g.description().map(String::from),
                )
            })
            .map_err(|e| Problem::new(shown, e.to_string()))
        }
    }
}

/// The graph a spec names.
pub fn resolve(spec: &GraphSpec, ctx: &GraphContext) -> Result<Graph, Problem> {
    let here = |msg: String| Problem::new(&ctx.file, msg).at(line_of(&ctx.text, "graph"), None);
    match spec {
        GraphSpec::Name(name) => {
            if let Some((n, text)) = BUILTIN.iter().find(|(n, _)| n == name) {
                return parse_graph_yaml(&format!("<built-in graph {n}>"), text, n);
            }
            if name == "grid10x10" {
                // the paper's scalability graph (Sec. V-D), the same as {grid: {width: 10, height: 10}}
                return graph::grid(10, 10).map_err(|e| here(e.to_string()));
            }
            let looks_like_path = name.contains('/') || name.contains('.') || name.contains('\\');
            if !looks_like_path {
                return Err(here(format!(
                    "unknown graph `{name}`: built-in graphs are {}; or give a path to a graph .yaml or an edge-list .csv",
                    builtin_names().join(", ")
                )));
            }
            let csv = name.to_ascii_lowercase().ends_with(".csv");
            load_path(ctx, name, None, csv)
        }
        GraphSpec::Map(m) => resolve_map(m, ctx).map_err(|p| {
            if p.file == ctx.file && p.line.is_none() {
                Problem {
                    line: line_of(&ctx.text, "graph"),
                    ..p
                }
            } else {
                p
            }
        }),
    }
}

fn resolve_map(m: &GraphMap, ctx: &GraphContext) -> Result<Graph, Problem> {
    let err = |e: graph::GraphError| Problem::new(&ctx.file, format!("graph: {e}"));
    if let Some(gf) = m.inline() {
        return gf.build("inline").map_err(err);
    }
    if let Some(g) = &m.grid {
        let gr = graph::grid(g.width, g.height).map_err(err)?;
        return with_depot(gr, m.depot.clone(), &ctx.file);
    }
    if let Some(l) = &m.line {
        let gr = graph::line(l.length).map_err(err)?;
        return with_depot(gr, m.depot.clone(), &ctx.file);
    }
    if let Some(f) = &m.file {
        return load_path(ctx, f, m.depot.clone(), false);
    }
    if let Some(f) = &m.csv {
        return load_path(ctx, f, m.depot.clone(), true);
    }
    Err(Problem::new(
        &ctx.file,
        "graph: nothing to build a graph from",
    ))
}

/// A graph by built-in name or path (relative to the working directory), for `rmures graph`.
pub fn load_named(name: &str) -> Result<Graph, super::ConfigError> {
    let ctx = GraphContext {
        file: name.to_string(),
        text: String::new(),
        dir: PathBuf::from("."),
    };
    resolve(&GraphSpec::Name(name.to_string()), &ctx).map_err(super::ConfigError::one)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_graphs_load_with_the_papers_sizes() {
        let ctx = GraphContext {
            file: "t".into(),
            text: String::new(),
            dir: PathBuf::from("."),
        };
        let sizes = [
            ("museum", 70, 93, "1"),
            ("office", 60, 65, "43"),
            ("fig4_toy", 3, 2, "D"),
            ("fig3_corridor", 3, 2, "D"),
        ];
        for (name, n, m, depot) in sizes {
            let g = resolve(&GraphSpec::Name(name.into()), &ctx).unwrap();
            assert_eq!((g.num_nodes(), g.num_edges()), (n, m), "{name}");
            assert_eq!(g.label(g.depot().unwrap()).as_str(), depot);
            assert!(g.source().is_some());
        }
        let museum = resolve(&GraphSpec::Name("museum".into()), &ctx).unwrap();
        assert_eq!(museum.max_degree(), 8);
        let office = resolve(&GraphSpec::Name("office".into()), &ctx).unwrap();
        assert_eq!(office.max_degree(), 10);
    }

    #[test]
    fn unknown_names_list_the_builtins() {
        let ctx = GraphContext {
            file: "exp.yaml".into(),
            text: "graph: musem\n".into(),
            dir: PathBuf::from("."),
        };
        let p = resolve(&GraphSpec::Name("musem".into()), &ctx).unwrap_err();
        assert_eq!(p.line, Some(1));
        assert!(p.message.contains("museum, office"), "{}", p.message);
    }
}
