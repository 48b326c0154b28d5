# Helpers shared by the bench scripts (sourced, not run).
# median: the median of the numbers on stdin, one per line (mean of the middle two if even).
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
