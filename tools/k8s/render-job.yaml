# The render tasks of a batch render: an Indexed Job, pod i (JOB_COMPLETION_INDEX) runs
# tools/batch/task.sh with seed BASE_SEED + i, writing /data/out/task-i.exr on the shared volume
# of tools/k8s/pvc.yaml. A restarted pod (node failure, eviction, restartPolicy OnFailure)
# resumes its checkpoint; a finished index exits at once, so re-applying the Job is safe.
# completions (the number of tasks) must equal TASKS in merge-job.yaml.
#
#   kubectl apply -f tools/k8s/render-job.yaml
#   kubectl wait --for=condition=complete --timeout=-1s job/plt-render
#   kubectl apply -f tools/k8s/merge-job.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: plt-render
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 24
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: render
          # any glibc image with bash: plt and the scripts come from the volume
          image: debian:bookworm-slim
          env:
            - {name: PLT, value: /data/plt/bin/plt}
            - {name: SCENE, value: /data/scene/cornell-box.xml}
            - {name: SPP, value: "256"}
            - {name: BASE_SEED, value: "0"}
            - {name: OUT, value: /data/out}
            # plt render options, split at white space
            - {name: RENDER_ARGS, value: "-D res=512"}
            - {name: CHECKPOINT_SECONDS, value: "300"}
          command:
            - bash
            - -c
            - >-
              read -r -a extra <<<"$RENDER_ARGS";
              exec bash /data/plt/tools/batch/task.sh "$SCENE" "$JOB_COMPLETION_INDEX" "$BASE_SEED" "$SPP" "$OUT" "${extra[@]}"
          resources:
            requests: {cpu: "8", memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: plt-data}
