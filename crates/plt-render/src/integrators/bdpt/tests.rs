//! bdpt against path and analytic results (see the list); scenes are inline.
