//! A mixed class graded by `midterm grade-class`: grades, resume, seeds, the CSV and JSON outputs.
