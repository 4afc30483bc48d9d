# The merge step of a batch render: once job/plt-render is complete, adds its TASKS outputs into
# /data/out/merged.exr (tools/batch/merge.sh; fails naming any missing or unfinished task).
#
#   kubectl wait --for=condition=complete --timeout=-1s job/plt-render
#   kubectl apply -f tools/k8s/merge-job.yaml
#   kubectl wait --for=condition=complete job/plt-merge
#   kubectl cp plt-data:/data/out/merged.exr merged.exr
apiVersion: batch/v1
kind: Job
metadata:
  name: plt-merge
spec:
  completions: 1
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: debian:bookworm-slim
          env:
            - {name: PLT, value: /data/plt/bin/plt}
            - {name: OUT, value: /data/out}
            # must equal completions and SPP of render-job.yaml
            - {name: TASKS, value: "8"}
            - {name: SPP, value: "256"}
          command:
            - bash
            - -c
            - exec bash /data/plt/tools/batch/merge.sh "$OUT" "$TASKS" "$SPP"
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: plt-data}
